#include "fish/opt/evaluate.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "fish/case/diagnostic.hpp"
#include "fish/case/run_files.hpp"
#include "fish/fsi/model.hpp"
#include "fish/fsi/run.hpp"
#include "fish/mbd/case_model.hpp"
#include "fish/mbd/dynamics.hpp"
#include "fish/post/run_folder.hpp"
#include "fish/post/summary.hpp"

namespace fish::opt {

namespace fs = std::filesystem;

namespace {

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

nlohmann::json metrics_of(const post::Summary& s, double mass) {
  const nlohmann::json summary = post::to_json(s);
  nlohmann::json m = {
      {"speed", s.speed},
      {"speed_bl", s.speed / s.setup.length},
      {"consumed_power", s.consumed_power},
      {"output_power", s.output_power},
      {"total_force", s.total_force},
      {"propulsive_force", s.propulsive_force},
      {"fluctuation", s.fluctuation_percent},
      {"reynolds", s.reynolds},
      {"mass", mass},
  };
  if (s.efficiency) m["froude_efficiency"] = *s.efficiency;
  if (s.strouhal) m["strouhal"] = *s.strouhal;
  // Cost of transport: the energy per unit mass and distance, P_c / (m |U|).
  if (s.speed != 0) m["cost_of_transport"] = s.consumed_power / (mass * std::abs(s.speed));
  nlohmann::json brief = summary;
  brief.erase("cycles");
  m["summary"] = brief;
  return m;
}

}  // namespace

double metric_value(const nlohmann::json& metrics, const std::string& name) {
  if (metrics.contains(name) && metrics[name].is_number()) return metrics[name].get<double>();
  if (name == "froude_efficiency") {
    const bool partial = metrics.contains("summary") && metrics["summary"].value("complete_cycles", 1) == 0;
    throw UndefinedMetric(partial ? "the Froude efficiency is undefined: the run is shorter than a period (time.end < time.period)"
                                  : "the Froude efficiency is undefined: the consumed power is not positive");
  }
  if (name == "cost_of_transport") throw UndefinedMetric("the cost of transport is undefined: the speed is zero");
  if (name == "strouhal") throw UndefinedMetric("the Strouhal number needs post.amplitude in the case");
  const nlohmann::json* at = metrics.contains("summary") ? &metrics["summary"] : nullptr;
  std::string rest = name;
  while (at && !rest.empty()) {
    const auto dot = rest.find('.');
    const std::string key = rest.substr(0, dot);
    at = at->is_object() && at->contains(key) ? &(*at)[key] : nullptr;
    rest = dot == std::string::npos ? "" : rest.substr(dot + 1);
  }
  if (at && at->is_number()) return at->get<double>();
  std::string known;
  std::vector<std::string> names;
  for (const auto& [k, v] : metrics.items())
    if (v.is_number()) known += (known.empty() ? "" : ", ") + k, names.push_back(k);
  const std::string guess = cases::closest_match(name, names);
  // No place here: the evaluator marks it where the study names the metric.
  throw cases::InputError({}, "", "no number '" + name + "' in the evaluation's metrics (" + known +
                                      ", or a dotted path into fishpost's summary.json)" +
                                      (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
}

nlohmann::json to_json(const Evaluation& e, const Study& s) {
  nlohmann::json x = nlohmann::json::object();
  for (std::size_t i = 0; i < s.parameters.size(); ++i) x[s.parameters[i].name] = e.x[i];
  nlohmann::json j = {{"id", e.id}, {"start", e.start}, {"parameters", x}, {"status", e.status},
                      {"wall_seconds", e.wall_seconds}, {"feasible", e.feasible}};
  if (!e.message.empty()) j["message"] = e.message;
  if (e.objective) j["objective"] = *e.objective;
  if (!e.constraints.empty()) j["constraints"] = e.constraints;
  if (e.backend) j["backend"] = *e.backend;
  if (!e.metrics.is_null()) j["metrics"] = e.metrics;
  return j;
}

Evaluation evaluation_from_json(const nlohmann::json& j, const Study& s) {
  Evaluation e;
  for (const char* key : {"id", "start"})
    if (!j.at(key).is_number_integer() || j.at(key).get<long long>() < 0 || j.at(key).get<long long>() > std::numeric_limits<int>::max())
      throw std::invalid_argument(std::string("'") + key + "' is not a count (got " + j.at(key).dump() + ")");
  e.id = j.at("id"), e.start = j.at("start"), e.status = j.at("status"), e.wall_seconds = j.at("wall_seconds");
  if (e.status != "ok" && e.status != "failed") throw std::invalid_argument("'status' is neither ok nor failed (got " + j.at("status").dump() + ")");
  e.feasible = j.value("feasible", false);
  for (const auto& p : s.parameters) e.x.push_back(j.at("parameters").at(p.name).get<double>());
  e.message = j.value("message", "");
  if (j.contains("objective")) e.objective = j["objective"].get<double>();
  if (j.contains("constraints")) e.constraints = j["constraints"].get<std::vector<double>>();
  if (j.contains("backend")) e.backend = j["backend"].get<std::string>();
  if (j.contains("metrics")) e.metrics = j["metrics"];
  return e;
}

Evaluator::Evaluator(const Study& study, const backend::Registry& registry, fs::path runs, std::function<int()> interrupt)
    : study_(study), registry_(registry), runs_(std::move(runs)), interrupt_(std::move(interrupt)) {
  const cases::Case c = case_for(initial());
  if (!c.time.period)
    throw cases::InputError(c.document.value_mark("/time"), "time.period",
                            "the base case has no period: fishopt runs each evaluation for run.cycles periods");
  period_ = *c.time.period;
  notices_ = c.notices;
}

std::vector<double> Evaluator::initial() const {
  std::vector<double> x;
  for (const auto& p : study_.parameters) x.push_back(p.initial ? *p.initial : p.value(0.5));
  return x;
}

cases::Case Evaluator::case_for(const std::vector<double>& x, const std::optional<std::string>& backend) const {
  cases::LoadOptions o;
  o.backend_schemas = registry_.config_schemas();
  o.refused_backends = registry_.refusals();
  o.backend = backend ? backend : study_.backend;
  o.overrides.insert(o.overrides.end(), study_.set.begin(), study_.set.end());
  for (std::size_t i = 0; i < study_.parameters.size(); ++i)
    o.overrides.push_back(cases::parse_override(study_.parameters[i].key + "=" + exact(x[i]), study_.parameters[i].at));
  for (const auto& l : study_.links) {
    const auto it = std::find_if(study_.parameters.begin(), study_.parameters.end(),
                                 [&](const Parameter& p) { return p.name == l.parameter; });
    o.overrides.push_back(cases::parse_override(l.key + "=" + exact(l.scale * x[it - study_.parameters.begin()] + l.offset), l.at));
  }
  // The run: cycles periods (known once the case is read: a first pass without time.end), the
  // study's fields, no surfaces, a checkpoint only at the end.
  for (const char* s : {"output.surfaces_every=0", "output.checkpoint_every=0"}) o.overrides.push_back(cases::parse_override(s));
  o.overrides.push_back(cases::parse_override("output.fields_every=" + std::to_string(study_.fields_every)));
  o.overrides.push_back(cases::parse_override("output.series_every=" + std::to_string(study_.series_every)));
  cases::Case first = cases::load_case(study_.base, o);
  if (!first.time.period) return first;
  o.overrides.push_back(cases::parse_override("time.end=" + exact(study_.cycles * *first.time.period)));
  return cases::load_case(study_.base, o);
}

Evaluation Evaluator::evaluate(const std::vector<double>& x, long id, int start,
                               const std::optional<std::string>& backend) const {
  const auto t0 = std::chrono::steady_clock::now();
  Evaluation e;
  e.id = id, e.start = start, e.x = x, e.backend = backend;
  char name[32];
  std::snprintf(name, sizeof name, "%s-%06ld", backend ? "verify" : "eval", id);
  const fs::path dir = runs_ / name;
  bool keep = study_.keep_runs;
  const auto fail = [&](const std::string& message) {
    e.status = "failed", e.message = message, e.objective.reset(), e.feasible = false, keep = true;
  };
  std::optional<cases::Case> c;
  try {
    c = case_for(x, backend);
    fsi::RunOptions ro;
    ro.output = dir;
    ro.force = true;
    ro.meta = {{"fishopt", {{"study", study_.name}, {"evaluation", id}, {"start", start}}}};
    ro.interrupt = interrupt_;
    fsi::run(*c, registry_.get(c->backend), fsi::model_description(*c), ro);
  } catch (const fsi::Interrupted&) {
    std::error_code ignored;
    fs::remove_all(dir, ignored);  // half a run: a resumed study runs this point again
    throw;
  } catch (const fsi::RunFailure& f) {
    fail(f.what());
  } catch (const backend::BackendError& f) {
    fail(f.what());
  } catch (const cases::InputError& f) {
    fail(f.what());  // a value the case refuses at this point
  }
  if (e.status == "ok") {
    post::SummaryOptions so;
    so.last_cycles = study_.average;
    so.axis = study_.heading_axis ? post::Axis::heading : post::Axis::earth_x;
    const post::Summary s =
        post::summarise(post::summary_setup(*c, so), post::read_series(dir / run_files::series), post::read_power_frames(dir));
    e.metrics = metrics_of(s, mbd::total_mass(mbd::build_model(*c)));
    // An unknown metric name throws cases::InputError out of here, marked where the study names
    // it: the study is wrong, not the point.
    const auto value_of = [&](const std::string& metric, const cases::SourceMark& mark, const std::string& key_path) {
      try {
        return metric_value(e.metrics, metric);
      } catch (const cases::InputError& unknown) {
        throw cases::InputError(mark, key_path, unknown.diagnostics().front().message);
      }
    };
    try {
      e.objective = value_of(study_.objective.metric, study_.objective.mark, study_.objective.key_path);
      if (!std::isfinite(*e.objective)) throw UndefinedMetric(study_.objective.metric + " is not finite");
      e.feasible = true;
      for (const auto& k : study_.constraints) {
        const double v = value_of(k.metric, k.mark, k.key_path);
        e.constraints.push_back(v);
        if (!std::isfinite(v) || (k.min && v < *k.min - k.tolerance) || (k.max && v > *k.max + k.tolerance)) e.feasible = false;
      }
    } catch (const UndefinedMetric& u) {
      fail(u.what());
    }
  }
  if (!keep) fs::remove_all(dir);
  e.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace fish::opt
