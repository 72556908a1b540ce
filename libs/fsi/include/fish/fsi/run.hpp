// The coupled time loop of DESIGN.md. Explicit coupling (once per step, as the thesis, Sec. 3.4):
// the MBD step from t to t + dt with the loads of t held, the backend's solve with the motion at
// t + dt, accept. Implicit coupling: the same step repeated with corrected loads (coupling.hpp)
// until the free accelerations change by less than coupling.tolerance (relative). The step is
// time.dt, or shorter (down to time.min_dt) when the backend's max_dt asks for it.
//
// Writes the run folder: case.resolved.yaml, meta.json, series.csv, surfaces/ + surfaces.pvd,
// fields/ + fields.pvd, and checkpoint/ (checkpoint.hpp) every output.checkpoint_every steps, at
// the end and when interrupted. A resumed run (RunOptions::resume) goes on from the newest
// checkpoint and writes series.csv and the frames byte for byte as an uninterrupted run would.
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

// The run stopped on a signal after writing a checkpoint.
struct Interrupted : std::runtime_error {
  Interrupted(int signal, const std::string& message) : std::runtime_error(message), signal(signal) {}
  int signal;
};

struct RunOptions {
  std::filesystem::path output;
  bool force = false;                 // write into a non-empty folder
  bool resume = false;                // go on from output's newest checkpoint (c: its case.resolved.yaml)
  std::optional<long> steps;          // stop after this many steps
  std::optional<double> until;        // stop at this time (s); infinity: at time.end
  nlohmann::json meta;                // written into meta.json (version, command line, ...)
  std::function<void(const std::string&)> progress;  // a progress line now and then (may be empty)
  double progress_interval = 5;                      // s between progress lines
  std::function<int()> interrupt;     // polled after every step: a signal number stops the run (may be empty)
  std::function<void(const std::string&)> warning;   // e.g. implicit coupling hit its cap (may be empty)
};

struct RunSummary {
  long steps = 0;
  double time = 0;
  double wall_seconds = 0;
  double mean_iterations = 0;  // coupling sub-iterations per step
  long capped_steps = 0;       // implicit steps stopped by coupling.max_iterations
  std::optional<long> resumed_from;  // the checkpoint's step, for a resumed run
};

// Throws FolderError for a folder it must not write into (or resume from), cases::InputError when
// the backend refuses the bodies where they start, backend::BackendError from the backend,
// RunFailure when the state or a load stops being finite, the backend reports
// an instability or needs a step below time.min_dt (meta.json says "failed", the last good
// checkpoint stays), Interrupted when options.interrupt returned a signal.
RunSummary run(const cases::Case& c, const backend::Plugin& plugin, const backend::ModelDescription& model,
               const RunOptions& options);

// What a run starts with: the backend (created from `model`) given the case's initial motion at
// t = 0 (solve with dt = 0), its loads per body of the model. fishrun --check calls it, so that a
// backend refusing the bodies where they start (off its grid, across an outlet) says so there.
// Throws cases::InputError, marked at reference.initial, when the backend refuses them (as run
// does), backend::BackendError from creating it.
std::vector<fish_wrench> initial_loads(const cases::Case& c, backend::Instance& backend, const backend::ModelDescription& model);

}  // namespace fish::fsi
