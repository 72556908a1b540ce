#include "fish/post/run_folder.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "fish/case/diagnostic.hpp"
#include "fish/case/number.hpp"
#include "fish/case/run_files.hpp"

namespace fish::post {

std::vector<Frame> read_collection(const std::filesystem::path& pvd) {
  std::vector<Frame> frames;
  if (!std::filesystem::exists(pvd)) return frames;
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_file(pvd.c_str());
  if (!parsed) throw cases::InputError({pvd.string(), 0, 0}, "", std::string("not an XML file: ") + parsed.description());
  const pugi::xml_node collection = doc.child("VTKFile").child("Collection");
  if (!collection || std::string(doc.child("VTKFile").attribute("type").value()) != "Collection")
    throw cases::InputError({pvd.string(), 0, 0}, "", "not a VTK collection (expected <VTKFile type=\"Collection\">)");
  for (const pugi::xml_node d : collection.children("DataSet"))
    frames.push_back({d.attribute("timestep").as_double(), pvd.parent_path() / d.attribute("file").value()});
  return frames;
}

std::vector<PowerFrame> read_power_frames(const std::filesystem::path& run) {
  std::vector<PowerFrame> out;
  for (const Frame& f : read_collection(run / run_files::fields_pvd)) {
    if (f.file.extension() != ".csv") continue;
    std::ifstream in(f.file);
    std::string line;
    if (!in || !std::getline(in, line) || line != "body,power,deformation_power") continue;
    PowerFrame p;
    p.time = f.time;
    int number = 1;
    while (std::getline(in, line)) {
      ++number;
      std::istringstream row(line);
      std::string body, power, deformation;
      if (!std::getline(row, body, ',') || !std::getline(row, power, ',') || !std::getline(row, deformation))
        throw cases::InputError({f.file.string(), number, 1}, "", "expected body,power,deformation_power");
      const std::optional<double> consumed = cases::parse_double(power), deformed = cases::parse_double(deformation);
      if (!consumed || !deformed)
        throw cases::InputError({f.file.string(), number, 1}, "", "expected numbers, found '" + line + "'");
      p.power.push_back(*consumed);
      p.deformation_power.push_back(*deformed);
      p.bodies.push_back(body);
    }
    out.push_back(std::move(p));
  }
  return out;
}

namespace {

// meta.json's object; none where the folder has no meta.json.
std::optional<nlohmann::json> read_meta(const std::filesystem::path& run) {
  const std::filesystem::path file = run / run_files::meta;
  std::ifstream in(file);
  if (!in) return std::nullopt;
  nlohmann::json meta = nlohmann::json::parse(in, nullptr, false);
  if (meta.is_discarded() || !meta.is_object()) throw cases::InputError({file.string(), 0, 0}, "", "not a JSON object");
  return meta;
}

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g s", t);
  return buf;
}

}  // namespace

std::optional<std::string> unfinished_run_warning(const std::filesystem::path& run, double reached, double end) {
  // The last step lands on time.end (libs/fsi's stretched steps), to round-off.
  if (reached >= end * (1 - 1e-9)) return std::nullopt;
  const std::optional<nlohmann::json> meta = read_meta(run);
  const std::string status = meta && meta->contains("status") && (*meta)["status"].is_string() ? (*meta)["status"].get<std::string>() : "";
  const std::string where = "at t = " + seconds(reached) + " of time.end = " + seconds(end);
  const std::string part = ": the figures are of the part it ran";
  if (status == "running") return "meta.json says the run is still running (or was killed): its series ends " + where + part;
  if (status == "interrupted") return "the run was interrupted " + where + " (fishrun --resume goes on)" + part;
  if (status == "failed") return "the run failed " + where + " (meta.json's failure says why)" + part;
  return "the run was stopped by --steps or --until " + where + part;
}

std::vector<std::string> read_run_warnings(const std::filesystem::path& run) {
  const std::filesystem::path file = run / run_files::meta;
  std::vector<std::string> out;
  const std::optional<nlohmann::json> read = read_meta(run);
  if (!read) return out;
  const nlohmann::json& meta = *read;
  if (!meta.contains("warnings")) return out;
  const nlohmann::json& w = meta.at("warnings");
  if (!w.is_array()) throw cases::InputError({file.string(), 0, 0}, "warnings", "expected a list of strings");
  for (const auto& line : w) {
    if (!line.is_string()) throw cases::InputError({file.string(), 0, 0}, "warnings", "expected a list of strings, found " + line.dump());
    out.push_back(line.get<std::string>());
  }
  return out;
}

}  // namespace fish::post
