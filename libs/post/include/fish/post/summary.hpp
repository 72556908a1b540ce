// The swimming figures of a run, in the thesis's definitions (cases.md "Definitions", thesis
// Sec. 3.5.3): cycles of the period, per-cycle means of every body's force, the total force
// F_T and the propulsive force F_P, quasi-steady detection, the mean speed U and its fluctuation,
// consumed and output power, Froude efficiency, Re and St, and for a swimmer pushed back (a
// current) the times its speed crosses zero and it is back at its start (thesis Ch. 6).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fish/case/case.hpp"
#include "fish/post/run_folder.hpp"
#include "fish/post/series.hpp"

namespace fish::post {

// The swimming direction: the earth's X axis (the thesis's "x components"), or the reference
// body's own x axis at each instant (a swimmer that turns still swims forward).
enum class Axis { earth_x, heading };

// What the summary needs of a case, with fishpost's options applied.
struct SummarySetup {
  std::string name;
  int dimension = 3;
  double period = 0;      // s
  double length = 0;      // m
  double viscosity = 1e-6;  // m^2/s
  std::optional<double> amplitude;  // m, for St
  std::string reference;  // the reference body
  std::vector<std::string> bodies, propulsors, actuated_joints, deforming_bodies;
  std::array<bool, 6> prescribed{};  // which of the reference body's DOFs (x, y, z, roll, pitch, yaw) are
  bool driven_reference() const {    // any of them
    for (bool p : prescribed)
      if (p) return true;
    return false;
  }
  std::optional<int> tow;            // post.tow: the prescribed translation (0 x, 1 y, 2 z) that is a tow
  std::array<double, 3> current{};   // post.current: the far water's velocity (earth frame, m/s)
  double force_tolerance = 0.05, speed_tolerance = 0.01;
  std::optional<int> last_cycles;  // average over the last N cycles instead of the quasi-steady ones
  Axis axis = Axis::earth_x;
};

struct SummaryOptions {
  std::optional<std::vector<std::string>> propulsors;
  std::optional<double> period, length, amplitude, force_tolerance, speed_tolerance;
  std::optional<int> last_cycles;
  Axis axis = Axis::earth_x;
};

// From a run's case: the case's `post` section, then the options. The default length is the
// swimmer's extent along the reference body's x axis at t = 0 (every body's mesh). Throws
// cases::InputError when the case has no period and none is given.
SummarySetup summary_setup(const cases::Case& c, const SummaryOptions& options);

// The extent of every body's mesh along the reference body's x axis in the pose at t = 0.
double swimmer_length(const cases::Case& c);

// The run's signals row by row along the swimming direction: the reference body's speed U
// (relative to setup.current), every body's force, F_T (all bodies), F_P (the propulsors), the
// actuated joints' power, the power of the drive of the reference body's prescribed DOFs but the
// tow (series.csv ref.power.*), the tow's (both zero where nothing is prescribed or a run folder
// from before 2026-12-24 lacks the columns) and P_out = F_P U.
struct Signals {
  std::vector<double> t, speed, total_force, propulsive_force, joint_power, reference_power, towing_power,
      output_power;
  bool reference_power_written = true;  // the series has the ref.power.* columns
  std::vector<std::vector<double>> body_force;  // per body of setup.bodies
  std::vector<std::array<double, 3>> axis;       // the direction at each row
};
Signals signals(const SummarySetup& setup, const Series& series);

struct CycleMeans {
  int index = 0;  // 0-based
  double start = 0, end = 0;
  double speed = 0, total_force = 0, propulsive_force = 0, consumed_power = 0, output_power = 0;
  double reference_power = 0, towing_power = 0;  // consumed_power is the joints'; these the drive's
  double propulsive_force_rms = 0, total_force_rms = 0;
  std::vector<double> body_force;  // along the axis, per body
  bool force_steady = false, speed_steady = false;
};

struct Summary {
  SummarySetup setup;
  std::string run;  // the folder
  std::vector<CycleMeans> cycles;  // complete cycles (the whole run when it has no period or is shorter)
  bool partial = false;            // shorter than its period: figures over the whole run
  bool quasi_steady() const { return cycles_to_quasi_steady.has_value(); }
  std::optional<int> cycles_to_quasi_steady;  // the cycles before the first of the quasi-steady ones
  int window_first = 0, window_last = 0;      // cycles averaged (0-based, inclusive)
  double speed = 0, speed_min = 0, speed_max = 0, fluctuation_percent = 0;
  double total_force = 0, propulsive_force = 0, consumed_power = 0, joint_power = 0, deformation_power = 0;
  double reference_power = 0;  // the drive of the reference body's prescribed DOFs but the tow
  std::optional<double> towing_power;  // with post.tow
  double output_power = 0;
  std::optional<double> efficiency, strouhal;
  double reynolds = 0;
  std::string consumed_power_source;
  // Pushed back (a current): the displacement along the axis fell below -1 % of the length. The
  // speed crosses zero where the displacement turns round, once it does before the run's end.
  bool pushed_back = false;
  std::optional<double> zero_crossing_time, back_at_start_time;  // s
  double heading_change_deg = 0;
  std::vector<std::array<double, 3>> body_force_mean;  // per body, earth frame, over the window
  std::vector<double> body_force_along;                // per body, along the axis, over the window
  std::vector<std::string> warnings;
};

// The units of a force and a power in a case of this dimension (2D: per metre of span).
const char* force_unit(int dimension);
const char* power_unit(int dimension);

// Throws cases::InputError when the series lacks a column it needs.
Summary summarise(const SummarySetup& setup, const Series& series, const std::vector<PowerFrame>& power = {});

nlohmann::json to_json(const Summary& s);
// A Markdown table of the figures, one column per run (several runs side by side).
std::string markdown(const std::vector<Summary>& runs);
// The same figures as CSV, one row per run.
std::string summary_csv(const std::vector<Summary>& runs);
// One row per cycle: its means and whether it is quasi-steady.
std::string cycles_csv(const Summary& s);

}  // namespace fish::post
