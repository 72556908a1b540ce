// The coupled time loop of DESIGN.md, explicit (once per step) coupling as in the thesis (Sec. 3.4):
// the MBD step from t to t + dt with the loads of t held, the backend's solve with the motion at
// t + dt, accept. Writes the run folder: case.resolved.yaml, meta.json, series.csv.
// (Implicit coupling, checkpoints and restart belong to the fishrun issue.)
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

struct RunOptions {
  std::filesystem::path output;
  bool force = false;                 // write into a non-empty folder
  std::optional<long> steps;          // stop after this many steps
  std::optional<double> until;        // stop at this time (s)
  nlohmann::json meta;                // written into meta.json (version, command line, ...)
  std::function<void(const std::string&)> progress;  // a progress line now and then (may be empty)
};

struct RunSummary {
  long steps = 0;
  double time = 0;
  double wall_seconds = 0;
};

// Throws FolderError for a folder it must not write into, backend::BackendError from the backend,
// std::runtime_error when the state stops being finite.
RunSummary run(const cases::Case& c, const backend::Plugin& plugin, const backend::ModelDescription& model,
               const RunOptions& options);

}  // namespace fish::fsi
