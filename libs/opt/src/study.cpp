#include "fish/opt/study.hpp"

#include <cmath>
#include <set>

#include <nlopt.hpp>

#include "fish/case/schema.hpp"
#include "study_schema_text.h"

namespace fish::opt {

double Parameter::value(double u) const {
  return log ? std::exp(std::log(lower) + u * (std::log(upper) - std::log(lower))) : lower + u * (upper - lower);
}

double Parameter::scaled(double v) const {
  return log ? (std::log(v) - std::log(lower)) / (std::log(upper) - std::log(lower)) : (v - lower) / (upper - lower);
}

const nlohmann::json& study_schema() {
  static const nlohmann::json schema = nlohmann::json::parse(fishkit_study_schema_text);
  return schema;
}

namespace {

using cases::Json;

// NLopt's name of an algorithm, or -1.
int algorithm_code(const std::string& name) {
  const std::string full = name.rfind("NLOPT_", 0) == 0 ? name.substr(6) : name;
  for (int a = 0; a < nlopt::NUM_ALGORITHMS; ++a) {
    const char* n = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (n && full == n) return a;
  }
  return -1;
}

std::vector<std::string> derivative_free_algorithms() {
  std::vector<std::string> names;
  for (int a = 0; a < nlopt::NUM_ALGORITHMS; ++a) {
    const std::string n = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(a));
    if (n.rfind("LN_", 0) == 0 || n.rfind("GN_", 0) == 0 || n == "AUGLAG" || n == "G_MLSL" || n == "G_MLSL_LDS") names.push_back(n);
  }
  return names;
}

}  // namespace

Study load_study(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  cases::Document doc = cases::load_yaml_document(file);
  std::vector<cases::Override> parsed;
  for (const auto& o : overrides) parsed.push_back(cases::parse_override(o));
  cases::apply_overrides(doc, parsed);
  std::vector<cases::Diagnostic> errors;
  const cases::ParamTable no_params;
  cases::SchemaWalker walker(study_schema(), no_params, 1.0);
  walker.walk(doc, errors);
  if (errors.empty()) cases::validate_document(doc, study_schema(), walker, errors);
  if (!errors.empty()) throw cases::InputError(errors);

  const Json& r = doc.root;
  const auto error = [&](const std::string& pointer, const std::string& message) {
    errors.push_back({doc.value_mark(pointer), cases::key_path(pointer), message});
  };
  Study s;
  s.file = file;
  s.document = r;
  s.name = r["name"];
  s.description = r.value("description", "");
  if (r["case"].is_string()) {
    std::filesystem::path path = r["case"].get<std::string>();
    if (path.is_relative()) path = file.parent_path() / path;
    try {
      s.base = cases::load_yaml_document(path);
    } catch (const cases::InputError& e) {
      // A missing case file: say where the study names it.
      if (!std::filesystem::exists(path)) throw cases::InputError(doc.value_mark("/case"), "case", "no case file " + path.string());
      throw;
    }
    s.base_label = path.string();
  } else {
    s.base = doc.subdocument("/case");
    s.base_label = file.string() + ": case";
  }
  if (r.contains("backend")) s.backend = r["backend"].get<std::string>();
  // Where a string's text starts (after its quote, if quoted).
  const auto text_mark = [&](const std::string& pointer) {
    const cases::NodeMark m = doc.mark(pointer);
    cases::SourceMark at = m.value;
    if (m.quoted) ++at.column;
    return at;
  };
  if (r.contains("set"))
    for (std::size_t i = 0; i < r["set"].size(); ++i)
      s.set.push_back(cases::parse_override(r["set"][i].get<std::string>(), text_mark("/set/" + std::to_string(i))));
  s.cycles = r["run"]["cycles"], s.average = r["run"]["average"], s.series_every = r["run"]["series_every"];
  s.fields_every = r["run"]["fields_every"];
  s.heading_axis = r["run"]["axis"] == "heading";
  if (s.average > s.cycles) error("/run/average", "averages over more cycles (" + std::to_string(s.average) + ") than it runs (" + std::to_string(s.cycles) + ")");

  std::set<std::string> names, keys;
  for (std::size_t i = 0; i < r["parameters"].size(); ++i) {
    const Json& p = r["parameters"][i];
    const std::string at = "/parameters/" + std::to_string(i);
    Parameter q;
    q.name = p["name"], q.key = p["key"], q.lower = p["lower"], q.upper = p["upper"], q.log = p["log"];
    q.at = text_mark(at + "/key");
    if (p.contains("initial")) q.initial = p["initial"].get<double>();
    if (!(q.upper > q.lower)) error(at + "/upper", "the upper bound must be above the lower bound (" + cases::shown(q.lower) + ")");
    if (q.log && !(q.lower > 0)) error(at + "/lower", "a log-scale parameter needs positive bounds");
    if (q.initial && (*q.initial < q.lower || *q.initial > q.upper))
      error(at + "/initial", cases::shown(*q.initial) + " is outside the bounds [" + cases::shown(q.lower) + ", " + cases::shown(q.upper) + "]");
    if (!names.insert(q.name).second) error(at + "/name", "a second parameter named '" + q.name + "'");
    if (!keys.insert(q.key).second) error(at + "/key", "a second parameter sets '" + q.key + "'");
    s.parameters.push_back(q);
  }
  if (r.contains("links"))
    for (std::size_t i = 0; i < r["links"].size(); ++i) {
      const Json& l = r["links"][i];
      const std::string at = "/links/" + std::to_string(i);
      Link k{l["key"], l["parameter"], l["scale"], l["offset"], text_mark(at + "/key")};
      if (!names.count(k.parameter)) {
        std::vector<std::string> known(names.begin(), names.end());
        const std::string guess = cases::closest_match(k.parameter, known);
        error(at + "/parameter", "no parameter named '" + k.parameter + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
      }
      if (!keys.insert(k.key).second) error(at + "/key", "'" + k.key + "' is set twice");
      s.links.push_back(k);
    }
  s.objective.metric = r["objective"]["metric"], s.objective.maximise = r["objective"]["goal"] == "maximise";
  s.objective.mark = doc.value_mark("/objective/metric");
  if (r.contains("constraints"))
    for (std::size_t i = 0; i < r["constraints"].size(); ++i) {
      const Json& c = r["constraints"][i];
      Constraint k;
      k.metric = c["metric"], k.tolerance = c["tolerance"];
      k.mark = doc.value_mark("/constraints/" + std::to_string(i) + "/metric");
      k.key_path = "constraints." + std::to_string(i) + ".metric";
      if (c.contains("min")) k.min = c["min"].get<double>();
      if (c.contains("max")) k.max = c["max"].get<double>();
      if (!k.min && !k.max) error("/constraints/" + std::to_string(i), "a constraint needs min, max or both");
      s.constraints.push_back(k);
    }
  const Json& a = r["algorithm"];
  s.algorithm = a["name"], s.local = a["local"], s.starts = a["starts"], s.seed = a["seed"];
  s.xtol_rel = a["xtol_rel"], s.ftol_rel = a["ftol_rel"], s.initial_step = a["initial_step"];
  const std::vector<std::string> usable = derivative_free_algorithms();
  for (const auto& [pointer, name] : {std::pair{"/algorithm/name", s.algorithm}, std::pair{"/algorithm/local", s.local}}) {
    if (algorithm_code(name) < 0) {
      error(pointer, "no NLopt algorithm '" + name + "'" + [&] {
        const std::string guess = cases::closest_match(name, usable);
        return guess.empty() ? std::string() : " (did you mean '" + guess + "'?)";
      }());
    } else if (std::find(usable.begin(), usable.end(), name) == usable.end()) {
      error(pointer, "'" + name + "' needs gradients, which the metrics do not have: use a derivative-free one (LN_ or GN_)");
    }
  }
  s.evaluations = r["budget"]["evaluations"];
  if (r["budget"].contains("wall_seconds")) s.wall_seconds = r["budget"]["wall_seconds"].get<double>();
  if (s.evaluations < s.starts) error("/budget/evaluations", "fewer evaluations than starts (" + std::to_string(s.starts) + ")");
  s.threads = r["threads"];
  s.keep_runs = r["keep_runs"];
  if (!errors.empty()) throw cases::InputError(errors);
  return s;
}

}  // namespace fish::opt
