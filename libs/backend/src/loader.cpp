#include "fish/backend/loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace fish::backend {

namespace fs = std::filesystem;

namespace {

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += items[i];
  }
  return out;
}

bool valid_name(std::string_view name) {
  if (name.empty() || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

fs::path executable_dir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

std::string plugin_file_name(std::string_view backend_name) {
  return "fishkit_" + std::string(backend_name) + ".so";
}

std::vector<fs::path> plugin_search_path(const std::vector<std::string>& user_dirs) {
  std::vector<fs::path> dirs;
  for (const auto& d : user_dirs) dirs.emplace_back(d);
  if (const char* env = std::getenv("FISHKIT_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) dirs.emplace_back(item);
  }
  dirs.emplace_back(FISHKIT_BUILD_PLUGIN_DIR);
  dirs.emplace_back(FISHKIT_INSTALL_PLUGIN_DIR);
  if (fs::path exe = executable_dir(); !exe.empty())
    dirs.push_back((exe / ".." / "lib" / "fishkit" / "plugins").lexically_normal());
  return dirs;
}

Plugin::Plugin(fs::path path, void* handle, const fish_backend_api* api)
    : path_(std::move(path)), handle_(handle), api_(api), name_(api->name) {
  schema_ = nlohmann::json::parse(api->config_schema);
}

Plugin::~Plugin() {
  if (handle_) dlclose(handle_);
}

std::unique_ptr<Plugin> load_plugin(const fs::path& file) {
  const std::string stem = file.stem().string();  // fishkit_<name>
  const std::string expected_name = stem.rfind("fishkit_", 0) == 0 ? stem.substr(8) : stem;
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw PluginError(std::string("cannot load: ") + dlerror());
  auto fail = [&](const std::string& why) -> std::unique_ptr<Plugin> {
    dlclose(handle);
    throw PluginError(why);
  };
  dlerror();
  auto entry = reinterpret_cast<fish_backend_entry_fn>(dlsym(handle, FISH_BACKEND_ENTRY_SYMBOL));
  if (!entry) return fail(std::string("no symbol '") + FISH_BACKEND_ENTRY_SYMBOL + "': not a fishkit backend");
  const fish_backend_api* api = entry();
  if (!api) return fail("fish_backend_entry() returned NULL");
  // Read only the version before trusting anything else in the table.
  if (api->abi_version != FISH_BACKEND_ABI_VERSION) {
    return fail("built for backend ABI version " + std::to_string(api->abi_version) +
                ", but this fishkit uses ABI version " + std::to_string(FISH_BACKEND_ABI_VERSION) +
                ": rebuild the plugin against this fishkit's fish/backend.h");
  }
  if (api->struct_size != sizeof(fish_backend_api))
    return fail("table size " + std::to_string(api->struct_size) + " differs from " +
                std::to_string(sizeof(fish_backend_api)) + " for the same ABI version");
  if (!api->name || !valid_name(api->name)) return fail("invalid backend name in its table");
  if (expected_name != api->name)
    return fail("file name says '" + expected_name + "' but the table names '" + api->name + "'");
  if (!api->version || !api->description || !api->config_schema || !api->create || !api->solve ||
      !api->accept || !api->write_fields || !api->save || !api->load || !api->last_error ||
      !api->destroy)
    return fail("its table lacks a required entry");
  try {
    return std::make_unique<Plugin>(file, handle, api);
  } catch (const nlohmann::json::exception& e) {
    return fail(std::string("its config schema is not valid JSON: ") + e.what());
  }
}

Registry Registry::discover(const std::vector<fs::path>& search_path) {
  Registry r;
  for (const auto& dir : search_path) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string fname = entry.path().filename().string();
      if (fname.rfind("fishkit_", 0) == 0 && entry.path().extension() == ".so")
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const std::string name = f.stem().string().substr(8);
      if (r.plugins_.count(name)) continue;  // shadowed by an earlier folder
      if (std::any_of(r.refused_.begin(), r.refused_.end(),
                      [&](const Refused& x) { return x.path.stem() == f.stem(); }))
        continue;
      try {
        r.plugins_.emplace(name, load_plugin(f));
      } catch (const PluginError& e) {
        r.refused_.push_back({name, f, e.what()});
      }
    }
  }
  return r;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, plugin] : plugins_) out.push_back(name);
  return out;  // std::map keeps them sorted
}

const Plugin* Registry::find(std::string_view name) const {
  auto it = plugins_.find(name);
  return it == plugins_.end() ? nullptr : it->second.get();
}

const Registry::Refused* Registry::refusal(std::string_view name) const {
  for (const auto& x : refused_)
    if (x.name == name) return &x;
  return nullptr;
}

namespace {
std::string refusal_message(const Registry::Refused& x) {
  return "backend '" + x.name + "' (" + x.path.string() + ") was refused: " + x.reason;
}
}  // namespace

std::map<std::string, std::string> Registry::refusals() const {
  std::map<std::string, std::string> out;
  for (const auto& x : refused_)
    if (!find(x.name)) out.emplace(x.name, refusal_message(x));
  return out;
}

const Plugin& Registry::get(std::string_view name) const {
  if (const Plugin* p = find(name)) return *p;
  if (const Refused* x = refusal(name)) throw PluginError(refusal_message(*x));
  const auto valid = names();
  throw PluginError("unknown backend '" + std::string(name) + "'; available: " +
                    (valid.empty() ? std::string("(none found)") : join(valid, ", ")));
}

std::map<std::string, nlohmann::json> Registry::config_schemas() const {
  std::map<std::string, nlohmann::json> out;
  for (const auto& [name, plugin] : plugins_) out.emplace(name, plugin->config_schema());
  return out;
}

fish_model_desc ModelDescription::view(std::vector<fish_body_desc>& storage) const {
  storage.clear();
  for (const auto& b : bodies) {
    fish_body_desc d{};
    d.name = b.name.c_str();
    d.parent = b.parent;
    d.deforming = b.deforming ? 1 : 0;
    d.mass = b.mass;
    std::copy(std::begin(b.center_of_mass), std::end(b.center_of_mass), d.center_of_mass);
    std::copy(std::begin(b.inertia), std::end(b.inertia), d.inertia);
    d.mesh.dimension = dimension;
    d.mesh.vertex_count = static_cast<int64_t>(b.vertices.size() / 3);
    d.mesh.vertices = b.vertices.data();
    d.mesh.element_count = static_cast<int64_t>(b.elements.size() / (dimension == 2 ? 2 : 3));
    d.mesh.elements = b.elements.data();
    storage.push_back(d);
  }
  fish_model_desc m{};
  m.dimension = dimension;
  m.body_count = static_cast<int32_t>(storage.size());
  m.bodies = storage.data();
  m.fluid_density = fluid_density;
  m.fluid_viscosity = fluid_viscosity;
  return m;
}

Instance::Instance(const Plugin& plugin, const nlohmann::json& config, const ModelDescription& model)
    : plugin_(plugin), body_count_(model.bodies.size()) {
  std::vector<fish_body_desc> storage;
  const fish_model_desc desc = model.view(storage);
  char error[1024] = {0};
  const std::string text = config.dump();
  self_ = plugin_.api().create(text.c_str(), &desc, error, sizeof error);
  if (!self_)
    throw BackendError("backend '" + plugin_.name() + "': " + (error[0] ? error : "create failed"),
                       FISH_ERROR);
}

nlohmann::json Instance::settings() {
  const char* text = plugin_.api().settings ? plugin_.api().settings(self_) : nullptr;
  if (!text || !*text) return nlohmann::json::object();
  nlohmann::json out = nlohmann::json::parse(text, nullptr, false);
  if (out.is_discarded() || !out.is_object())
    throw BackendError("backend '" + plugin_.name() + "': its settings are not a JSON object: " + text, FISH_ERROR);
  return out;
}

std::vector<std::array<double, 2>> Instance::power() {
  std::vector<double> flat(2 * body_count_, 0.0);
  check(plugin_.api().power(self_, flat.data()), "power");
  std::vector<std::array<double, 2>> out(body_count_);
  for (std::size_t k = 0; k < body_count_; ++k) out[k] = {flat[2 * k], flat[2 * k + 1]};
  return out;
}

std::vector<std::string> Instance::warnings() {
  std::vector<std::string> out;
  const char* text = plugin_.api().warnings ? plugin_.api().warnings(self_) : nullptr;
  if (!text) return out;
  std::string line;
  for (const char* c = text;; ++c) {
    if (*c == '\n' || *c == '\0') {
      if (!line.empty()) out.push_back("backend '" + plugin_.name() + "': " + line);
      line.clear();
      if (*c == '\0') break;
    } else {
      line.push_back(*c);
    }
  }
  return out;
}

Instance::~Instance() {
  if (self_) plugin_.api().destroy(self_);
}

void Instance::check(int code, const char* what) const {
  if (code == FISH_OK) return;
  const char* msg = plugin_.api().last_error(self_);
  throw BackendError("backend '" + plugin_.name() + "' " + what + ": " +
                         (msg && *msg ? msg : "failed without a message"),
                     code);
}

void Instance::solve(double t, double dt, const std::vector<fish_body_motion>& motion,
                     std::vector<fish_wrench>& loads) {
  if (motion.size() != body_count_)
    throw std::invalid_argument("Instance::solve: motion has " + std::to_string(motion.size()) +
                                " entries for " + std::to_string(body_count_) + " bodies");
  loads.assign(body_count_, fish_wrench{});
  check(plugin_.api().solve(self_, t, dt, motion.data(), loads.data()), "solve");
}

void Instance::accept() { check(plugin_.api().accept(self_), "accept"); }

void Instance::write_fields(const fs::path& dir, int64_t frame) {
  check(plugin_.api().write_fields(self_, dir.c_str(), frame), "write_fields");
}

void Instance::save(const fs::path& file) { check(plugin_.api().save(self_, file.c_str()), "save"); }

void Instance::load(const fs::path& file) { check(plugin_.api().load(self_, file.c_str()), "load"); }

void Instance::added_mass(int body, double out[36]) {
  if (!plugin_.api().added_mass) throw BackendError("backend has no added-mass estimate", FISH_ERROR);
  check(plugin_.api().added_mass(self_, body, out), "added_mass");
}

double Instance::max_dt() {
  if (!plugin_.api().max_dt) throw BackendError("backend reports no max_dt", FISH_ERROR);
  double dt = 0;
  check(plugin_.api().max_dt(self_, &dt), "max_dt");
  return dt;
}

}  // namespace fish::backend
