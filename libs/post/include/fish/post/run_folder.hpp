// What fishpost reads from a run folder besides series.csv: its case, the frames listed in a
// ParaView collection (.pvd), the per-body power a backend writes beside its fields, and what the
// run warned of.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fish::post {

struct Frame {
  double time = 0;
  std::filesystem::path file;  // absolute (the run folder joined with the collection's entry)
};

// The datasets of a collection in order; an absent file gives none. Throws cases::InputError for a
// file that is not a VTK collection.
std::vector<Frame> read_collection(const std::filesystem::path& pvd);

// A backend's per-body power at one frame: fields/<name>_NNNNNN.csv with the header
// "body,power,deformation_power" (W; 2D: W/m), as the hydro backend writes with panel_forces.
struct PowerFrame {
  double time = 0;
  std::vector<std::string> bodies;
  std::vector<double> power, deformation_power;
};

// Every such file the run's fields.pvd lists, in time order.
std::vector<PowerFrame> read_power_frames(const std::filesystem::path& run);

// What the run warned of, as fishrun printed it (meta.json's "warnings": the backend's and the
// coupling's, each line once). None for a folder without meta.json or a run from before fishrun
// kept them; throws cases::InputError for a meta.json that is not a JSON object, or whose
// "warnings" is not a list of strings.
std::vector<std::string> read_run_warnings(const std::filesystem::path& run);

// Why the run's figures cover only part of the case, when they do: a run that ends (series.csv's
// last time, `reached`) before time.end (`end`), in meta.json's words for it (status running,
// interrupted or failed; a finished one stopped by --steps or --until). None for a run that
// reached time.end. Throws cases::InputError as read_run_warnings.
std::optional<std::string> unfinished_run_warning(const std::filesystem::path& run, double reached, double end);

}  // namespace fish::post
