// One evaluation of a study: the base case with the design parameters (and links) set, run in
// this process through libs/fsi into its own run folder, and summarised by libs/post. A run that
// fails (a blow-up, a backend error, a value the case refuses) is an evaluation with status
// "failed" and its message, not an exception.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/backend/loader.hpp"
#include "fish/case/case.hpp"
#include "fish/opt/study.hpp"

namespace fish::opt {

struct Evaluation {
  long id = 0;                  // 0-based, in the order they finished
  int start = 0;                // the multi-start it belongs to
  std::vector<double> x;        // parameter values, in the study's order
  std::string status = "ok";    // ok | failed
  std::string message;          // why it failed
  nlohmann::json metrics;       // speed, speed_bl, ..., and "summary" (fishpost's summary.json)
  std::optional<double> objective;
  std::vector<double> constraints;  // each constraint's metric value
  bool feasible = false;            // ok and every constraint met (within its tolerance)
  double wall_seconds = 0;
  std::optional<std::string> backend;  // a verification's backend (else the study's)
};

nlohmann::json to_json(const Evaluation& e, const Study& s);
Evaluation evaluation_from_json(const nlohmann::json& j, const Study& s);

// A metric that this evaluation does not define (the efficiency of a run with no consumed power):
// the evaluation fails.
struct UndefinedMetric : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A metric's value from an evaluation's metrics: a shortcut name, else a dotted path into the
// summary; throws UndefinedMetric for a shortcut this run lacks, cases::InputError for a name
// that is no metric (naming those there are).
double metric_value(const nlohmann::json& metrics, const std::string& name);

class Evaluator {
 public:
  // Checks the study against its base case (the parameters' keys, the period) by building the
  // case at the initial point; throws cases::InputError. `interrupt` (may be empty) is polled by
  // each run after every step: a signal's number stops it.
  Evaluator(const Study& study, const backend::Registry& registry, std::filesystem::path runs,
            std::function<int()> interrupt = {});

  // The initial point (the parameters' initial values, else the middle of their bounds).
  std::vector<double> initial() const;
  // The case one evaluation runs; throws cases::InputError.
  cases::Case case_for(const std::vector<double>& x, const std::optional<std::string>& backend = std::nullopt) const;
  // Runs and summarises; thread-safe. Exceptions only for what is not the evaluation's own
  // failure (a folder that cannot be written, an internal error), and fsi::Interrupted when the
  // interrupt stopped the run (the evaluation is not finished: its folder is removed).
  Evaluation evaluate(const std::vector<double>& x, long id, int start,
                      const std::optional<std::string>& backend = std::nullopt) const;

  const Study& study() const { return study_; }
  double period() const { return period_; }
  // What the case at the initial point tells of keys it leaves unused (cases::Case::notices).
  const std::vector<cases::Diagnostic>& notices() const { return notices_; }

 private:
  const Study& study_;
  const backend::Registry& registry_;
  std::filesystem::path runs_;
  std::function<int()> interrupt_;
  double period_ = 0;
  std::vector<cases::Diagnostic> notices_;
};

}  // namespace fish::opt
