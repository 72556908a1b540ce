#include "fish/fsi/checkpoint.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <regex>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>
#include <xxhash.h>

#include "fish/case/diagnostic.hpp"
#include "fish/case/run_files.hpp"
#include "fish/fsi/files.hpp"

namespace fish::fsi {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

template <class Vector>
json numbers(const Vector& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

template <class Vector>
void read_numbers(const json& a, Vector& v) {
  if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != v.size()) throw std::runtime_error("wrong length");
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = a[static_cast<std::size_t>(i)].get<double>();
}

json frames_json(const std::vector<Frame>& frames) {
  json a = json::array();
  for (const Frame& f : frames) a.push_back({{"time", f.time}, {"files", f.files}});
  return a;
}

std::vector<Frame> frames_of(const json& a) {
  std::vector<Frame> out;
  for (const auto& f : a) out.push_back({f.at("time").get<double>(), f.at("files").get<std::vector<std::string>>()});
  return out;
}

json to_json(const Checkpoint& c) {
  json loads = json::array();
  for (const fish_wrench& w : c.loads)
    loads.push_back({w.force[0], w.force[1], w.force[2], w.moment[0], w.moment[1], w.moment[2]});
  json added = json::array();
  for (const mbd::Vec6& a : c.added_held) added.push_back(numbers(a));
  json j = {{"format", "fishkit checkpoint 1"},
            {"build", c.build},
            {"case_hash", std::to_string(c.case_hash)},
            {"step", c.step},
            {"time", c.time},
            {"stretch", {{"time", c.stretch_time}, {"step", c.stretch_step}, {"dt", c.stretch_dt}}},
            {"state",
             {{"position", numbers(c.state.position)},
              {"orientation", {c.state.orientation.w(), c.state.orientation.x(), c.state.orientation.y(), c.state.orientation.z()}},
              {"twist", numbers(c.state.twist)},
              {"angle", numbers(c.state.angle)},
              {"rate", numbers(c.state.rate)}}},
            {"loads", loads},
            {"loads_dt", c.loads_dt},
            {"added_held", added},
            {"iterations", c.iterations},
            {"capped", c.capped},
            {"series_bytes", c.series_bytes},
            {"surfaces", frames_json(c.surfaces)},
            {"fields", frames_json(c.fields)},
            {"end", c.end}};
  if (c.max_steps) j["max_steps"] = *c.max_steps;
  if (c.closing) j["closing"] = true;
  return j;
}

Checkpoint from_json(const json& j) {
  if (j.value("format", "") != "fishkit checkpoint 1") throw std::runtime_error("not a fishkit checkpoint (format 1)");
  Checkpoint c;
  c.build = j.at("build").get<std::string>();
  const std::string hash = j.at("case_hash").get<std::string>();
  const auto [end, ec] = std::from_chars(hash.data(), hash.data() + hash.size(), c.case_hash);
  if (ec != std::errc() || end != hash.data() + hash.size()) throw std::runtime_error("case_hash: not a 64-bit number");
  c.step = j.at("step").get<long>();
  c.time = j.at("time").get<double>();
  if (c.step < 0 || !(c.time >= 0) || !std::isfinite(c.time)) throw std::runtime_error("step or time: not a step of a run");
  c.stretch_time = j.at("stretch").at("time").get<double>();
  c.stretch_step = j.at("stretch").at("step").get<long>();
  c.stretch_dt = j.at("stretch").at("dt").get<double>();
  const json& s = j.at("state");
  read_numbers(s.at("position"), c.state.position);
  const auto q = s.at("orientation").get<std::vector<double>>();
  if (q.size() != 4) throw std::runtime_error("orientation: 4 numbers expected");
  c.state.orientation = mbd::Quat(q[0], q[1], q[2], q[3]);
  read_numbers(s.at("twist"), c.state.twist);
  c.state.angle.resize(static_cast<Eigen::Index>(s.at("angle").size()));
  c.state.rate.resize(static_cast<Eigen::Index>(s.at("rate").size()));
  read_numbers(s.at("angle"), c.state.angle);
  read_numbers(s.at("rate"), c.state.rate);
  for (const auto& w : j.at("loads")) {
    const auto v = w.get<std::vector<double>>();
    if (v.size() != 6) throw std::runtime_error("a load: 6 numbers expected");
    fish_wrench f{};
    for (int i = 0; i < 3; ++i) f.force[i] = v[i], f.moment[i] = v[3 + i];
    c.loads.push_back(f);
  }
  // Absent before 2026-12-25 (the loads then held as forces): 0, which holds them so.
  c.loads_dt = j.value("loads_dt", 0.0);
  if (!(c.loads_dt >= 0) || !std::isfinite(c.loads_dt)) throw std::runtime_error("loads_dt: not a step");
  // Before 2026-12-25 the stabilisation held a body-frame acceleration (added_last), which does
  // not give the earth-frame wrench held now.
  if (j.contains("added_last") && !j.at("added_last").empty())
    throw std::runtime_error(
        "written by a fishkit before 2026-12-25, whose added-mass stabilisation held what this one does not: it cannot "
        "be resumed; run the case again");
  for (const auto& a : j.value("added_held", json::array())) {
    mbd::Vec6 v;
    read_numbers(a, v);
    c.added_held.push_back(v);
  }
  c.iterations = j.at("iterations").get<long>();
  c.capped = j.at("capped").get<long>();
  c.series_bytes = j.at("series_bytes").get<std::uintmax_t>();
  c.surfaces = frames_of(j.at("surfaces"));
  c.fields = frames_of(j.at("fields"));
  c.end = j.at("end").get<double>();
  if (j.contains("max_steps")) c.max_steps = j.at("max_steps").get<long>();
  c.closing = j.value("closing", false);  // absent before 2026-12-24
  return c;
}

std::string stem(long step) { return "step-" + std::to_string(step); }

// FNV-1a 64, continued from h over n bytes.
std::uint64_t fnv1a(std::uint64_t h, const char* bytes, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(bytes[i])) * 1099511628211ull;
  return h;
}
constexpr std::uint64_t fnv_start = 1469598103934665603ull;

// The file's bytes, a buffer at a time.
template <class Update>
void read_file(const fs::path& file, Update&& update) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    update(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
}

// FNV-1a of a file: what the backend files of checkpoints written before 2026-12-25 carry
// (`backend_hash`). One byte at a time, it took 2.8 ns a byte: 0.11 s for the 3D benchmark's
// 39 MB checkpoint, 14 % of a one-step run.
std::uint64_t file_hash(const fs::path& file) {
  std::uint64_t h = fnv_start;
  read_file(file, [&](const char* bytes, std::size_t n) { h = fnv1a(h, bytes, n); });
  return h;
}

// XXH3 (64 bits) of a file, libxxhash's streaming form: what checkpoints carry since 2026-12-25
// (`backend_xxh3`), read at the speed of the page cache.
std::uint64_t file_xxh3(const fs::path& file) {
  const std::unique_ptr<XXH3_state_t, XXH_errorcode (*)(XXH3_state_t*)> state(XXH3_createState(), XXH3_freeState);
  if (!state || XXH3_64bits_reset(state.get()) == XXH_ERROR) throw std::runtime_error("cannot start a hash of " + file.string());
  read_file(file, [&](const char* bytes, std::size_t n) { XXH3_64bits_update(state.get(), bytes, n); });
  return XXH3_64bits_digest(state.get());
}

// The record's own hash: of its text without the hash, as nlohmann::json writes it (keys sorted,
// doubles in their shortest exact form), which a parsed record writes again the same.
std::uint64_t record_hash(json j) {
  j.erase("record_hash");
  return text_hash(j.dump());
}

std::uint64_t stored_hash(const json& j, const char* key) {
  const std::string text = j.at(key).get<std::string>();
  std::uint64_t h = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), h);
  if (ec != std::errc() || end != text.data() + text.size()) throw std::runtime_error(std::string(key) + ": not a 64-bit number");
  return h;
}

}  // namespace

std::uint64_t text_hash(const std::string& text) { return fnv1a(fnv_start, text.data(), text.size()); }

void write_checkpoint(const fs::path& run_folder, const Checkpoint& checkpoint,
                      const std::function<void(const fs::path&)>& save_backend) {
  const fs::path dir = run_folder / run_files::checkpoint;
  fs::create_directories(dir);
  const std::string name = stem(checkpoint.step);
  const fs::path backend_tmp = dir / (name + ".backend.tmp");
  try {
    save_backend(backend_tmp);
  } catch (...) {  // the older checkpoint stays; a torn temporary would only take more of a full disk
    std::error_code ignored;
    fs::remove(backend_tmp, ignored);
    throw;
  }
  fs::rename(backend_tmp, dir / (name + ".backend"));
  // Both files carry a hash, so that one damaged after it was written (a disk's error, a hand's
  // edit) is refused at --resume instead of going on from a state that was never the run's.
  json record = to_json(checkpoint);
  record["backend_xxh3"] = std::to_string(file_xxh3(dir / (name + ".backend")));
  record["record_hash"] = std::to_string(record_hash(record));
  write_file_atomically(dir / (name + ".json"), record.dump(1) + "\n");
  // The new one is complete: drop the others (and any temporary a kill left behind).
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string f = entry.path().filename().string();
    if (f != name + ".json" && f != name + ".backend") fs::remove(entry.path());
  }
}

std::optional<StoredCheckpoint> latest_checkpoint(const fs::path& run_folder) {
  const fs::path dir = run_folder / run_files::checkpoint;
  if (!fs::is_directory(dir)) return std::nullopt;
  static const std::regex pattern("step-([0-9]+)\\.json");
  std::optional<long> newest;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string f = entry.path().filename().string();
    if (!std::regex_match(f, m, pattern)) continue;
    const long step = std::stol(m[1]);
    if (fs::exists(dir / (stem(step) + ".backend")) && (!newest || step > *newest)) newest = step;
  }
  if (!newest) return std::nullopt;
  const fs::path file = dir / (stem(*newest) + ".json");
  std::ifstream in(file, std::ios::binary);
  const fs::path backend_file = dir / (stem(*newest) + ".backend");
  try {
    const json record = json::parse(in);
    StoredCheckpoint stored{from_json(record), backend_file};
    // What reads as a checkpoint and is not the one written: a changed number, a damaged
    // backend file. (Checkpoints written before 2026-12-24 have no hashes: read as they are; those
    // written before 2026-12-25 carry the backend file's FNV-1a.)
    if (record.contains("record_hash") && stored_hash(record, "record_hash") != record_hash(record))
      throw std::runtime_error("the record does not match the hash written with it (it was changed or damaged after)");
    const bool backend_changed = record.contains("backend_xxh3") ? stored_hash(record, "backend_xxh3") != file_xxh3(backend_file)
                                 : record.contains("backend_hash") && stored_hash(record, "backend_hash") != file_hash(backend_file);
    if (backend_changed)
      throw std::runtime_error(backend_file.filename().string() +
                               " does not match the hash written with the record (it was changed or damaged after)");
    return stored;
  } catch (const std::exception& e) {  // the folder given is not one to resume: bad input
    throw cases::InputError({file.string(), 0, 0}, "", std::string("not a checkpoint fishrun can resume from: ") + e.what());
  }
}

}  // namespace fish::fsi
