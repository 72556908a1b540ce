// Checkpoints of a run: everything the time loop needs to go on from a step exactly as if it had
// never stopped (the multibody state, the loads held over the next step, the coupling's memory,
// the counters, where series.csv ended, the frames written), beside the backend's own file.
//
// Layout: <run>/checkpoint/step-<N>.backend (written by the backend's save) and
// <run>/checkpoint/step-<N>.json (this record). Each is written to a temporary name and renamed,
// the JSON last: a checkpoint exists once its JSON does, so a kill at any instant leaves either the
// previous checkpoint or the new one, never a torn one. Older checkpoints are removed after the
// new one is in place. Doubles go through JSON in the shortest form that reads back to the same
// double (nlohmann::json), so a restored run continues bit for bit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fish/backend.h"
#include "fish/mbd/data.hpp"

namespace fish::fsi {

// Output written at one step: its time and files (relative to the run folder).
struct Frame {
  double time = 0;
  std::vector<std::string> files;
};

struct Checkpoint {
  long step = 0;
  double time = 0;
  // The current stretch of equal steps: t = stretch_time + (step - stretch_step) * stretch_dt, so
  // that a fixed-step run has t = step * dt exactly.
  double stretch_time = 0;
  long stretch_step = 0;
  double stretch_dt = 0;
  mbd::State state;
  std::vector<fish_wrench> loads;      // the backend's loads at `time`, held over the next step
  double loads_dt = 0;                 // the step they were measured over (0: the loads at t = 0)
  // Added-mass stabilisation: the wrench held over the next step, per body (earth frame: force,
  // moment about the earth origin; run.cpp's AddedMass).
  std::vector<mbd::Vec6> added_held;
  long iterations = 0;                 // coupling sub-iterations so far
  long capped = 0;                     // implicit steps stopped by coupling.max_iterations
  std::uintmax_t series_bytes = 0;     // the length of series.csv at this step
  std::vector<Frame> surfaces, fields; // frames written so far
  // The step's outputs were its invocation's last (--until, --steps, time.end): a series row and
  // frames written off their schedule where the step is not a multiple of theirs, which a run
  // that goes on from here removes (an uninterrupted run has none there).
  bool closing = false;
  double end = 0;                      // where the run was to stop: time ...
  std::optional<long> max_steps;       // ... or step count
  std::uint64_t case_hash = 0;         // of case.resolved.yaml
  std::string build;                   // fishkit version and git hash of the binary that wrote it
};

// Writes checkpoint/step-<N>.backend through save_backend(path), then checkpoint/step-<N>.json,
// then removes the older checkpoints.
void write_checkpoint(const std::filesystem::path& run_folder, const Checkpoint& checkpoint,
                      const std::function<void(const std::filesystem::path&)>& save_backend);

struct StoredCheckpoint {
  Checkpoint checkpoint;
  std::filesystem::path backend_file;
};

// The newest complete checkpoint of the run folder, or nothing. Throws std::runtime_error for a
// checkpoint that does not parse.
std::optional<StoredCheckpoint> latest_checkpoint(const std::filesystem::path& run_folder);

// 64-bit FNV-1a of a text (stable across builds and machines).
std::uint64_t text_hash(const std::string& text);

}  // namespace fish::fsi
