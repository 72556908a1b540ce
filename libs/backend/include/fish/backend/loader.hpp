// Finding, loading and checking backend plugins; a RAII handle over one backend instance.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/backend.h"

namespace fish::backend {

// A plugin could not be used (ABI mismatch, missing symbol, unknown name, ...).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A backend reported an error (or an instability) through its table.
class BackendError : public std::runtime_error {
 public:
  BackendError(const std::string& message, int code) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }  // FISH_ERROR or FISH_UNSTABLE
 private:
  int code_;
};

// The folders searched for plugins, in order: user folders (--plugin-path), FISHKIT_PLUGIN_PATH
// (colon-separated), the build folder, the install folder, and <exe>/../lib/fishkit/plugins.
std::vector<std::filesystem::path> plugin_search_path(const std::vector<std::string>& user_dirs);

// The file name of a backend plugin: fishkit_<name>.so
std::string plugin_file_name(std::string_view backend_name);

// One loaded plugin (the shared library stays open while this object lives).
class Plugin {
 public:
  Plugin(std::filesystem::path path, void* handle, const fish_backend_api* api);
  ~Plugin();
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;

  const fish_backend_api& api() const { return *api_; }
  const std::string& name() const { return name_; }
  const std::filesystem::path& path() const { return path_; }
  const nlohmann::json& config_schema() const { return schema_; }

 private:
  std::filesystem::path path_;
  void* handle_;
  const fish_backend_api* api_;
  std::string name_;
  nlohmann::json schema_;
};

// Loads one plugin file; throws PluginError with the reason when it is refused.
std::unique_ptr<Plugin> load_plugin(const std::filesystem::path& file);

// Every plugin found on a search path, by name (the first found wins), and those refused.
class Registry {
 public:
  struct Refused {
    std::string name;  // the backend the file would have been (fishkit_<name>.so)
    std::filesystem::path path;
    std::string reason;
  };

  static Registry discover(const std::vector<std::filesystem::path>& search_path);

  std::vector<std::string> names() const;  // sorted
  const Plugin* find(std::string_view name) const;
  // Throws PluginError: refused (with the reason) or unknown (with the sorted valid names).
  const Plugin& get(std::string_view name) const;
  const std::vector<Refused>& refused() const { return refused_; }
  // The plugin of that name that was refused, if one was (else nullptr).
  const Refused* refusal(std::string_view name) const;
  std::map<std::string, nlohmann::json> config_schemas() const;
  // Each refused plugin's name and what get() says of it: for the case loader, which reports a
  // case naming one (its backend, a backends section) with that reason (cases::LoadOptions).
  std::map<std::string, std::string> refusals() const;

 private:
  std::map<std::string, std::unique_ptr<Plugin>, std::less<>> plugins_;
  std::vector<Refused> refused_;
};

// Storage behind a fish_model_desc: keeps the strings and arrays the C structs point to alive.
struct ModelDescription {
  struct Body {
    std::string name;
    int parent = -1;
    bool deforming = false;
    double mass = 0;
    double center_of_mass[3] = {0, 0, 0};
    double inertia[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    std::vector<double> vertices;       // 3 per vertex
    std::vector<int64_t> elements;      // dimension per element
  };
  int dimension = 3;
  double fluid_density = 1000;
  double fluid_viscosity = 1e-6;
  std::vector<Body> bodies;

  // A C view; valid while this object is alive and unchanged.
  fish_model_desc view(std::vector<fish_body_desc>& storage) const;
};

// One backend instance; every call throws BackendError on failure.
class Instance {
 public:
  Instance(const Plugin& plugin, const nlohmann::json& config, const ModelDescription& model);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  void solve(double t, double dt, const std::vector<fish_body_motion>& motion,
             std::vector<fish_wrench>& loads);
  void accept();
  void write_fields(const std::filesystem::path& dir, int64_t frame);
  void save(const std::filesystem::path& file);
  void load(const std::filesystem::path& file);
  bool has_added_mass() const { return plugin_.api().added_mass != nullptr; }
  void added_mass(int body, double out[36]);
  bool has_max_dt() const { return plugin_.api().max_dt != nullptr; }
  // The largest stable dt the backend reports at its accepted state.
  double max_dt();
  const Plugin& plugin() const { return plugin_; }
  // What the backend warned of since the previous call (the first: since create), a line each,
  // prefixed with its name (none: empty).
  std::vector<std::string> warnings();
  // What the backend chose and runs with (its settings entry), a JSON object (none: empty);
  // throws BackendError if the text is not one.
  nlohmann::json settings();
  bool has_power() const { return plugin_.api().power != nullptr; }
  // Each body's power into the fluid and its deformation's part at the accepted state, a pair per
  // body (the power entry).
  std::vector<std::array<double, 2>> power();

 private:
  void check(int code, const char* what) const;
  const Plugin& plugin_;
  fish_backend* self_ = nullptr;
  std::size_t body_count_ = 0;
};

}  // namespace fish::backend
