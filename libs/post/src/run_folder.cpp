#include "fish/post/run_folder.hpp"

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

std::vector<std::string> read_run_warnings(const std::filesystem::path& run) {
  const std::filesystem::path file = run / run_files::meta;
  std::vector<std::string> out;
  std::ifstream in(file);
  if (!in) return out;
  const nlohmann::json meta = nlohmann::json::parse(in, nullptr, false);
  if (meta.is_discarded() || !meta.is_object()) throw cases::InputError({file.string(), 0, 0}, "", "not a JSON object");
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
