// The NLopt search of a study: each start an NLopt run on the parameters scaled to [0, 1] (log
// where asked), the starts in parallel threads; every evaluation journaled (journal.hpp) and, on
// resume, answered from the journal when NLopt asks for a point already evaluated, so that no
// finished evaluation runs again. Failed evaluations are penalised (the start's worst objective
// so far, plus its magnitude and 1) and their constraints reported violated; an exception that is
// not an evaluation's failure stops every start and is rethrown with its own message.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/backend/loader.hpp"
#include "fish/opt/evaluate.hpp"
#include "fish/opt/study.hpp"

namespace fish::opt {

struct OptimiseOptions {
  std::filesystem::path output;  // opt/: journal.jsonl, runs/, best.yaml, summary.json, convergence.png
  bool resume = false;
  std::optional<int> threads;    // overrides the study's
  std::optional<std::string> verify_with;  // re-run the best candidates and the initial point on this backend
  int verify_best = 3;                     // how many of the best (distinct points)
  std::function<void(const std::string&)> progress;  // a line per evaluation (may be empty)
  std::function<void(const std::string&)> warning;   // the base case's notices, once (may be empty)
  // Polled before each evaluation and by each run after every step (may be empty): a signal's
  // number stops the study with what is journaled (OptimiseResult::interrupted); an evaluation
  // it stops mid-run is dropped, to run again on resume.
  std::function<int()> interrupt;
};

struct StartResult {
  int start = 0;
  std::string result;   // NLopt's result code, e.g. "XTOL_REACHED", "MAXEVAL_REACHED"; or
                        // "WALL_TIME_REACHED", "INTERRUPTED" (begun or not when the signal came)
  int evaluations = 0;  // NLopt's calls (journaled ones included)
  std::optional<double> best;
};

struct OptimiseResult {
  std::vector<Evaluation> evaluations;  // every one of the study, in id order (resumed ones too)
  std::vector<StartResult> starts;
  std::optional<Evaluation> best, initial;
  // A candidate on the study's backend and again on the verification's; the initial point's
  // verification (the baseline) comes last, unless it is among the best.
  struct Verified {
    Evaluation study, verified;
    bool initial = false;
  };
  std::vector<Verified> verified;
  long verifications_journaled = 0;  // answered from a resumed study's journal, not run again
  std::string algorithm;  // as run (e.g. "AUGLAG + LN_BOBYQA")
  long new_evaluations = 0, journaled = 0, failed = 0;
  double wall_seconds = 0, evaluations_per_second = 0;
  int interrupted = 0;     // the signal that stopped the study (0: it ran to its end)
  nlohmann::json summary;  // what summary.json holds
};

// Runs (or resumes) the study into options.output. Throws cases::InputError for a study that
// does not fit its case, std::runtime_error when the output cannot be written.
OptimiseResult optimise(const Study& study, const backend::Registry& registry, const OptimiseOptions& options);

// The OpenMP threads each start's runs get (the backends that thread their work: ib, hydro's
// blades): the threads available (OMP_NUM_THREADS or the cores) shared equally by the starts
// that run at once, at least one, so that the starts do not oversubscribe the cores. A backend's
// own `threads` key still overrides it for its runs.
int openmp_threads_per_start(int available, int starts_at_once);

}  // namespace fish::opt
