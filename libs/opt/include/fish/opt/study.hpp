// A fishopt study (study.yaml, schemas/study.schema.json): the base case, the design parameters
// with their bounds and links, the objective and constraints on fishpost's summary metrics, the
// NLopt algorithm and the budget.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/case/document.hpp"

namespace fish::opt {

struct Parameter {
  std::string name, key;
  double lower = 0, upper = 1;
  std::optional<double> initial;
  bool log = false;
  std::optional<cases::SourceMark> at;  // where key is written: the case's refusal of it points there

  // Between the scaled coordinate u in [0, 1] (linear, or in log on a log scale) and the value.
  double value(double u) const;
  double scaled(double value) const;
};

struct Link {
  std::string key, parameter;
  double scale = 1, offset = 0;
  std::optional<cases::SourceMark> at;  // where key is written
};

// A metric's name may be a dotted path into fishpost's summary, which only an evaluation can
// check: each keeps where it is written (mark, key path), for that error.
struct Goal {
  std::string metric;
  bool maximise = true;
  cases::SourceMark mark;
  std::string key_path = "objective.metric";
};

struct Constraint {
  std::string metric;
  std::optional<double> min, max;
  double tolerance = 0;
  cases::SourceMark mark;
  std::string key_path;
};

struct Study {
  std::string name, description;
  std::filesystem::path file;              // the study file
  cases::Document base;                    // the base case (a file's, or the inlined one)
  std::string base_label;                  // the case file, or "<file>: case" when inlined
  std::optional<std::string> backend;
  std::vector<cases::Override> set;        // overrides of the base case, marked in the study file
  int cycles = 10, average = 3, series_every = 1, fields_every = 0;
  bool heading_axis = false;
  std::vector<Parameter> parameters;
  std::vector<Link> links;
  Goal objective;
  std::vector<Constraint> constraints;
  std::string algorithm = "LN_COBYLA", local = "LN_BOBYQA";
  int starts = 1;
  unsigned seed = 1;
  double xtol_rel = 1e-4, ftol_rel = 0, initial_step = 0.1;
  int evaluations = 100;
  std::optional<double> wall_seconds;
  int threads = 0;
  bool keep_runs = false;
  cases::Json document;  // the study as validated (defaults filled, order kept), for the output folder
};

// The study schema (schemas/study.schema.json, built into the library).
const nlohmann::json& study_schema();

// Reads and validates a study; overrides (fishopt -s) apply to the study file itself. Throws
// cases::InputError (file:line:col: key.path: message).
Study load_study(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

}  // namespace fish::opt
