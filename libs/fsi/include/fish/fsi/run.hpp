// The coupled time loop of DESIGN.md. Explicit coupling (once per step, as the thesis, Sec. 3.4):
// the MBD step from t to t + dt with the loads of t held, the backend's solve with the motion at
// t + dt, accept. Implicit coupling: the same step repeated with corrected loads (coupling.hpp)
// until the free accelerations change by less than coupling.tolerance (relative). Writes the run
// folder: case.resolved.yaml, meta.json, series.csv. (Checkpoints and restart: the fishrun issue.)
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "fish/backend/loader.hpp"
#include "fish/case/case.hpp"

namespace fish::fsi {

// The output folder cannot be used (not a folder, or not empty without force).
struct FolderError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The run cannot go on (the state or a load stopped being finite): the message says where.
struct RunFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::filesystem::path output;
  bool force = false;                 // write into a non-empty folder
  std::optional<long> steps;          // stop after this many steps
  std::optional<double> until;        // stop at this time (s)
  nlohmann::json meta;                // written into meta.json (version, command line, ...)
  std::function<void(const std::string&)> progress;  // a progress line now and then (may be empty)
  std::function<void(const std::string&)> warning;   // e.g. implicit coupling hit its cap (may be empty)
};

struct RunSummary {
  long steps = 0;
  double time = 0;
  double wall_seconds = 0;
  double mean_iterations = 0;  // coupling sub-iterations per step
  long capped_steps = 0;       // implicit steps stopped by coupling.max_iterations
};

// Throws FolderError for a folder it must not write into, backend::BackendError from the backend,
// RunFailure when the state or a load stops being finite.
RunSummary run(const cases::Case& c, const backend::Plugin& plugin, const backend::ModelDescription& model,
               const RunOptions& options);

}  // namespace fish::fsi
