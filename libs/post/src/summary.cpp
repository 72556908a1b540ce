#include "fish/post/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "fish/case/diagnostic.hpp"

namespace fish::post {

namespace {

using Column = std::vector<double>;

std::string number(double v, const char* format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::array<double, 3> heading_of(double w, double x, double y, double z) {
  return {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};
}

double dot(const std::array<double, 3>& a, double x, double y, double z) { return a[0] * x + a[1] * y + a[2] * z; }

// Along the direction, row by row: a body's force, or the reference body's velocity.
Column along(const Series& s, const std::vector<std::array<double, 3>>& axis, const std::string& prefix,
             const std::string& x, const std::string& y, const std::string& z) {
  const Column &cx = s.column(prefix + x), &cy = s.column(prefix + y), &cz = s.column(prefix + z);
  Column out(s.rows());
  for (std::size_t r = 0; r < out.size(); ++r) out[r] = dot(axis[r], cx[r], cy[r], cz[r]);
  return out;
}

double rms(const Column& t, const Column& y, double t0, double t1) {
  Column square(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) square[i] = y[i] * y[i];
  return std::sqrt(std::max(0.0, time_mean(t, square, t0, t1)));
}

}  // namespace

const char* force_unit(int dimension) { return dimension == 2 ? "N/m" : "N"; }
const char* power_unit(int dimension) { return dimension == 2 ? "W/m" : "W"; }

SummarySetup summary_setup(const cases::Case& c, const SummaryOptions& o) {
  SummarySetup s;
  s.name = c.name;
  s.dimension = c.dimension;
  s.viscosity = c.fluid.viscosity;
  s.reference = c.reference.body;
  for (const auto& b : c.bodies) {
    s.bodies.push_back(b.name);
    if (b.deformation) s.deforming_bodies.push_back(b.name);
  }
  for (const auto& j : c.joints)
    if (j.type == cases::JointType::revolute && j.drive == cases::JointDrive::actuated) s.actuated_joints.push_back(j.name);
  for (int k = 0; k < 6; ++k) s.prescribed[k] = c.reference.dofs[k].mode == cases::DofMode::prescribed;
  s.tow = c.post.tow;
  s.current = c.post.current;
  if (o.propulsors) s.propulsors = *o.propulsors;
  else if (c.post.propulsors_given) s.propulsors = c.post.propulsors;
  else if (c.bodies.size() == 1)
    s.propulsors = {c.bodies.front().name};  // a lone body (a foil, a cylinder) propels itself
  else
    for (const auto& b : c.bodies)
      if (b.name != c.reference.body) s.propulsors.push_back(b.name);
  for (const auto& p : s.propulsors)
    if (std::find(s.bodies.begin(), s.bodies.end(), p) == s.bodies.end())
      throw cases::InputError({"--propulsors", 0, 0}, "", "no body named '" + p + "' (bodies: " + [&] {
        std::string all;
        for (const auto& b : s.bodies) all += (all.empty() ? "" : ", ") + b;
        return all;
      }() + ")");
  const std::optional<double> period = o.period ? o.period : c.time.period;
  s.period = period.value_or(0.0);
  s.length = o.length ? *o.length : c.post.length ? *c.post.length : swimmer_length(c);
  s.amplitude = o.amplitude ? o.amplitude : c.post.amplitude;
  s.force_tolerance = o.force_tolerance.value_or(c.post.force_tolerance.value_or(0.05));
  s.speed_tolerance = o.speed_tolerance.value_or(c.post.speed_tolerance.value_or(0.01));
  s.last_cycles = o.last_cycles;
  s.axis = o.axis;
  return s;
}

Signals signals(const SummarySetup& setup, const Series& series) {
  Signals g;
  g.t = series.time();
  const std::size_t rows = series.rows();
  g.axis.assign(rows, {1, 0, 0});
  if (setup.axis == Axis::heading) {
    const Column &qw = series.column("ref.qw"), &qx = series.column("ref.qx"), &qy = series.column("ref.qy"),
                 &qz = series.column("ref.qz");
    for (std::size_t r = 0; r < rows; ++r) g.axis[r] = heading_of(qw[r], qx[r], qy[r], qz[r]);
  }
  g.speed = along(series, g.axis, "ref.", "vx", "vy", "vz");
  // Relative to the water far away (post.current): a foil held in a stream moves through it.
  for (std::size_t r = 0; r < rows; ++r) g.speed[r] -= dot(g.axis[r], setup.current[0], setup.current[1], setup.current[2]);
  g.total_force.assign(rows, 0.0), g.propulsive_force.assign(rows, 0.0), g.joint_power.assign(rows, 0.0);
  g.reference_power.assign(rows, 0.0), g.towing_power.assign(rows, 0.0);
  g.output_power.assign(rows, 0.0);
  for (const auto& b : setup.bodies) {
    g.body_force.push_back(along(series, g.axis, b + ".", "Fx", "Fy", "Fz"));
    const bool propels = std::find(setup.propulsors.begin(), setup.propulsors.end(), b) != setup.propulsors.end();
    for (std::size_t r = 0; r < rows; ++r) {
      g.total_force[r] += g.body_force.back()[r];
      if (propels) g.propulsive_force[r] += g.body_force.back()[r];
    }
  }
  for (const auto& j : setup.actuated_joints) {
    const Column& p = series.column(j + ".power");
    for (std::size_t r = 0; r < rows; ++r) g.joint_power[r] += p[r];
  }
  if (setup.driven_reference()) {
    static const char* parts[] = {"ref.power.x", "ref.power.y", "ref.power.z", "ref.power.rotation"};
    g.reference_power_written = series.has(parts[0]);
    for (int k = 0; k < 4 && g.reference_power_written; ++k) {
      Column& into = setup.tow && *setup.tow == k ? g.towing_power : g.reference_power;
      const Column& part = series.column(parts[k]);
      for (std::size_t r = 0; r < rows; ++r) into[r] += part[r];
    }
  }
  for (std::size_t r = 0; r < rows; ++r) g.output_power[r] = g.propulsive_force[r] * g.speed[r];  // P_out = F_P U
  return g;
}

Summary summarise(const SummarySetup& setup, const Series& series, const std::vector<PowerFrame>& power) {
  Summary out;
  out.setup = setup;
  const Signals g = signals(setup, series);
  const Column &t = g.t, &speed = g.speed, &total = g.total_force, &propulsive = g.propulsive_force,
               &joints = g.joint_power, &drive = g.reference_power, &tow = g.towing_power, &output = g.output_power;
  const auto& body_force = g.body_force;
  const auto& axis = g.axis;
  const std::size_t rows = series.rows();
  // A run stopped at its start (--steps 0) has no time to average over: its "means" would be one
  // row's values.
  if (rows < 2)
    throw cases::InputError({series.file.string(), 3, 1}, "",
                            "one row (t = " + number(t.front()) + " s): a summary needs a run that covers some time (two rows or more)");
  const double covered = t.back() - t.front();
  // fishrun --until (and fishrun before it landed on time.end) stops a run at the step nearest
  // its time, up to half a step short of it: a cycle that ends within half the series' last
  // interval after its last row counts as complete, its mean taken to that row.
  const double slack = rows >= 2 ? 0.5 * (t[rows - 1] - t[rows - 2]) : 0.0;
  const bool whole_run = !(setup.period > 0) || covered + slack < setup.period * (1 - 1e-12);
  const double T = whole_run ? covered : setup.period;
  if (!(setup.period > 0))
    out.warnings.push_back("the case gives no period (time.period, or --period): the whole run is one cycle");
  else if (whole_run)
    out.warnings.push_back("the run covers " + number(covered) + " s, less than one period (" + number(setup.period) +
                           " s): the figures are over the whole run, not over a cycle, and there is no Froude "
                           "efficiency (part of the power goes into the motion's kinetic energy)");
  out.partial = whole_run && setup.period > 0;
  // A cycle's means need the series' rows inside it: a period under two rows apart has none to
  // average (and would count more cycles than an int holds); under 8 rows the means alias, as the
  // frames' power does below.
  if (!whole_run && rows >= 2) {
    const double spacing = covered / static_cast<double>(rows - 1), per_period = setup.period / spacing;
    if (per_period < 2)
      throw cases::InputError({"period", 0, 0}, "",
                              number(setup.period) + " s is shorter than two rows of the series (a row every " +
                                  number(spacing) + " s on average): no cycle can be averaged; check time.period "
                                  "(or --period)");
    if (per_period < 8)
      out.warnings.push_back("the series has " + number(per_period, "%.3g") +
                             " rows a period: its cycle means are only as good as that; a smaller "
                             "output.series_every samples it more densely");
  }
  const Column &qw = series.column("ref.qw"), &qx = series.column("ref.qx"), &qy = series.column("ref.qy"),
               &qz = series.column("ref.qz");

  // Complete cycles.
  const double t0 = t.front();
  const int n = std::max(1, static_cast<int>(std::floor((covered + (whole_run ? 0.0 : slack)) / T * (1 + 1e-12))));
  for (int k = 0; k < n; ++k) {
    CycleMeans m;
    m.index = k;
    m.start = t0 + k * T, m.end = std::min(t0 + (k + 1) * T, t.back());
    m.speed = time_mean(t, speed, m.start, m.end);
    m.total_force = time_mean(t, total, m.start, m.end);
    m.propulsive_force = time_mean(t, propulsive, m.start, m.end);
    m.consumed_power = time_mean(t, joints, m.start, m.end);
    m.reference_power = time_mean(t, drive, m.start, m.end);
    m.towing_power = time_mean(t, tow, m.start, m.end);
    m.output_power = time_mean(t, output, m.start, m.end);
    m.propulsive_force_rms = rms(t, propulsive, m.start, m.end);
    m.total_force_rms = rms(t, total, m.start, m.end);
    for (const auto& f : body_force) m.body_force.push_back(time_mean(t, f, m.start, m.end));
    const double scale = setup.propulsors.empty() ? m.total_force_rms : m.propulsive_force_rms;
    m.force_steady = std::abs(m.total_force) <= setup.force_tolerance * scale;
    m.speed_steady = k > 0 && std::abs(m.speed - out.cycles.back().speed) <= setup.speed_tolerance * std::abs(m.speed);
    out.cycles.push_back(std::move(m));
  }

  // Quasi-steady: from the first cycle after which every cycle passes both tests.
  int first = n;
  while (first > 0 && out.cycles[first - 1].force_steady && out.cycles[first - 1].speed_steady) --first;
  if (first < n) out.cycles_to_quasi_steady = first;
  if (setup.last_cycles) {
    out.window_first = std::max(0, n - *setup.last_cycles);
    if (*setup.last_cycles > n && !whole_run)
      out.warnings.push_back("averaged over the " + std::to_string(n) + " complete cycles the run has, not the last " +
                             std::to_string(*setup.last_cycles) + " asked for");
  } else if (out.quasi_steady()) {
    out.window_first = first;
  } else {
    out.window_first = n - 1;
    if (!whole_run)
      out.warnings.push_back("not quasi-steady by the end of the run (tolerances: force " + number(setup.force_tolerance) +
                           ", speed " + number(setup.speed_tolerance) + "): the figures are the last cycle's");
  }
  out.window_last = n - 1;
  const double w0 = out.cycles[out.window_first].start, w1 = out.cycles[out.window_last].end;

  out.speed = time_mean(t, speed, w0, w1);
  std::tie(out.speed_min, out.speed_max) = range_over(t, speed, w0, w1);
  out.fluctuation_percent = out.speed != 0 ? 50 * (out.speed_max - out.speed_min) / std::abs(out.speed) : 0;
  // A swimmer that goes nowhere on average (in the vacuum backend, or flapping symmetrically)
  // still has a mean speed, of the stroke's recoil and round-off: every figure relative to U is then
  // of that (the pufferfish in vacuum: U -1e-8 m/s, a fluctuation of 1.2e5 %). Not told where the
  // case prescribes the reference body's translation (the passive flapping wing's stroke, a tow):
  // its speed is the case's, not swum.
  const bool swum = !setup.prescribed[0] && !setup.prescribed[1] && !setup.prescribed[2];
  if (const double swing = out.speed_max - out.speed_min; swum && swing > 0 && std::abs(out.speed) < 0.01 * swing)
    out.warnings.push_back("the mean speed U = " + number(out.speed, "%.3g") + " m/s is under 1 % of its swing over the averaged "
                           "cycles (" + number(out.speed_min, "%.3g") + " to " + number(out.speed_max, "%.3g") +
                           " m/s): the swimmer hardly moves on average, and the speed fluctuation, Re, St and efficiency, "
                           "all relative to U, say little");
  out.total_force = time_mean(t, total, w0, w1);
  out.propulsive_force = time_mean(t, propulsive, w0, w1);
  out.joint_power = time_mean(t, joints, w0, w1);
  out.output_power = time_mean(t, output, w0, w1);
  out.reference_power = time_mean(t, drive, w0, w1);
  if (setup.tow) out.towing_power = time_mean(t, tow, w0, w1);
  std::vector<std::string> sources;
  if (!setup.actuated_joints.empty()) sources.push_back("joints (sum of torque x rate)");
  if (setup.driven_reference()) {
    if (!g.reference_power_written)
      out.warnings.push_back("the reference body's motion is prescribed but the run's series.csv has no ref.power.* "
                             "columns (fishrun writes them since 2026-12-24): P_c leaves the power of that drive out");
    else if (std::count(setup.prescribed.begin(), setup.prescribed.end(), true) > (setup.tow ? 1 : 0))
      sources.push_back(std::string("the reference body's prescribed motion (ref.power.*") +
                        (setup.tow ? std::string(", not the tow along ") + "xyz"[*setup.tow] : std::string()) + ")");
  }

  // Deforming bodies: the power their deformation puts into the fluid, as the backend gives it: in
  // every series row (B.deformation_power, its power entry), else in the per-body power files of
  // the field frames (a backend without the entry, a run folder from before it, 2026-12-24).
  const bool in_series = std::all_of(setup.deforming_bodies.begin(), setup.deforming_bodies.end(),
                                     [&](const std::string& b) { return series.has(b + ".deformation_power"); });
  if (!setup.deforming_bodies.empty() && in_series) {
    Column values(rows, 0.0);
    for (const auto& b : setup.deforming_bodies) {
      const Column& p = series.column(b + ".deformation_power");
      for (std::size_t r = 0; r < rows; ++r) values[r] += p[r];
    }
    out.deformation_power = time_mean(t, values, w0, w1);
    sources.push_back("deforming bodies' surface power from the backend (series.csv B.deformation_power)");
  } else if (!setup.deforming_bodies.empty()) {
    Column times, values;
    for (const auto& f : power) {
      double sum = 0;
      for (double p : f.deformation_power) sum += p;
      times.push_back(f.time), values.push_back(sum);
    }
    if (times.size() >= 2 && times.front() <= w0 + 1e-9 * T && times.back() >= w1 - 1e-9 * T) {
      out.deformation_power = time_mean(times, values, w0, w1);
      sources.push_back("deforming bodies' surface power from the backend (" + std::to_string(times.size()) +
                        " field frames)");
      // The trapezoidal rule over a period's N equally spaced samples is exact for the harmonics
      // below N and aliases the rest: a fin's power, at twice its stroke frequency and above, needs
      // about 8 (the cupping fin on ib: 5 frames a cycle gave -0.09 mW, 50 gave -0.04).
      const double inside = static_cast<double>(std::count_if(times.begin(), times.end(), [&](double x) {
        return x >= w0 - 1e-9 * T && x <= w1 + 1e-9 * T;
      }));
      const double per_period = setup.period > 0 && w1 > w0 ? (inside - 1) * setup.period / (w1 - w0) : inside;
      if (per_period < 8)
        out.warnings.push_back("the deforming bodies' power is sampled " + number(per_period, "%.3g") +
                               " times a period (at the field frames): its mean is only as good as that; a smaller "
                               "output.fields_every samples it more densely");
    } else {
      out.warnings.push_back("the deforming bodies' power is not in the run (fields with the backend's per-body power, "
                             "which ib writes with every field frame and hydro with panel_forces, covering the averaged "
                             "cycles: output.fields_every): P_c leaves it out");
    }
  }
  for (const auto& part : sources) out.consumed_power_source += (out.consumed_power_source.empty() ? "" : " + ") + part;
  if (sources.empty()) out.consumed_power_source = "none";
  out.consumed_power = out.joint_power + out.reference_power + out.deformation_power;
  // Over part of a cycle the consumed power also goes into (or comes back from) the kinetic
  // energy of the body's and the fluid's periodic motion, so the ratio is not an efficiency (a
  // run of a tenth of a period can give thousands of per cent): only whole cycles get one (the
  // warning above says so).
  if (out.consumed_power > 0 && !out.partial) out.efficiency = out.output_power / out.consumed_power;
  out.reynolds = std::abs(out.speed) * setup.length / setup.viscosity;
  // St = f A / U with f the motion's frequency, 1 / period (the whole run's length only where the
  // case gives no period).
  const double motion_period = setup.period > 0 ? setup.period : T;
  if (setup.amplitude && out.speed != 0) out.strouhal = *setup.amplitude / (motion_period * std::abs(out.speed));

  // Pushed back (a current, thesis Ch. 6): when the swimmer's displacement along the axis falls
  // below -1 % of its length, the speed crosses zero where the displacement is least (the upward
  // crossing of U nearest before it) and the swimmer is back at its start when the displacement
  // is back at zero. Both over the ground: U here is the earth-frame speed, whatever post.current.
  // A displacement least at the last row has not turned round: the swimmer is still going back,
  // and an earlier upward crossing (a stroke's blip) is not the one the thesis means. Along the
  // heading the displacement is the speed's integral (the path along the swimmer's own axis), so
  // that a swimmer turning round is not taken as one pushed back along its first heading.
  {
    const Column& x = series.column("ref.x");
    Column travelled(rows), ground(rows);
    for (std::size_t r = 0; r < rows; ++r) {
      ground[r] = speed[r] + dot(axis[r], setup.current[0], setup.current[1], setup.current[2]);
      travelled[r] = setup.axis == Axis::earth_x ? x[r] - x[0]
                     : r == 0              ? 0.0
                                           : travelled[r - 1] + 0.5 * (ground[r - 1] + ground[r]) * (t[r] - t[r - 1]);
    }
    const std::size_t least = std::min_element(travelled.begin(), travelled.end()) - travelled.begin();
    out.pushed_back = travelled[least] < -0.01 * setup.length;
    if (out.pushed_back && least + 1 < rows) {
      for (std::size_t r = least + 1; r > 0; --r)
        if (ground[r - 1] < 0 && ground[r] >= 0) {
          out.zero_crossing_time = t[r - 1] + (t[r] - t[r - 1]) * (-ground[r - 1]) / (ground[r] - ground[r - 1]);
          break;
        }
      for (std::size_t r = least + 1; r < rows; ++r)
        if (travelled[r] >= 0) {
          out.back_at_start_time = t[r - 1] + (t[r] - t[r - 1]) * (-travelled[r - 1]) / (travelled[r] - travelled[r - 1]);
          break;
        }
    }
  }
  const auto h0 = heading_of(qw.front(), qx.front(), qy.front(), qz.front());
  const auto h1 = heading_of(qw.back(), qx.back(), qy.back(), qz.back());
  const double cx = h0[1] * h1[2] - h0[2] * h1[1], cy = h0[2] * h1[0] - h0[0] * h1[2], cz = h0[0] * h1[1] - h0[1] * h1[0];
  out.heading_change_deg = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot(h0, h1[0], h1[1], h1[2])) * 180 / M_PI;
  for (const auto& f : body_force) out.body_force_along.push_back(time_mean(t, f, w0, w1));
  for (const auto& b : setup.bodies) {
    std::array<double, 3> f;
    const char* comp[] = {".Fx", ".Fy", ".Fz"};
    for (int i = 0; i < 3; ++i) f[i] = time_mean(t, series.column(b + comp[i]), w0, w1);
    out.body_force_mean.push_back(f);
  }
  return out;
}

nlohmann::json to_json(const Summary& s) {
  using nlohmann::json;
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  const int d = s.setup.dimension;
  json bodies = json::object();
  for (std::size_t b = 0; b < s.setup.bodies.size(); ++b) bodies[s.setup.bodies[b]] = s.body_force_mean[b];
  json cycles = json::array();
  for (const auto& c : s.cycles) {
    json per_body = json::object();
    for (std::size_t b = 0; b < s.setup.bodies.size(); ++b) per_body[s.setup.bodies[b]] = c.body_force[b];
    cycles.push_back({{"cycle", c.index + 1}, {"start", c.start}, {"end", c.end}, {"speed", c.speed},
                      {"total_force", c.total_force}, {"propulsive_force", c.propulsive_force},
                      {"joint_power", c.consumed_power}, {"reference_power", c.reference_power},
                      {"towing_power", c.towing_power},
                      {"output_power", c.output_power}, {"body_force", per_body},
                      {"force_steady", c.force_steady}, {"speed_steady", c.speed_steady}});
  }
  const double T = s.setup.period > 0 ? s.setup.period : std::nan("");
  const auto periods = [&](const std::optional<double>& v) { return v ? json(*v / T) : json(nullptr); };
  return {
      {"run", s.run},
      {"case", s.setup.name},
      {"dimension", d},
      {"axis", s.setup.axis == Axis::heading ? "heading" : "x"},
      {"current", s.setup.current},
      {"period", s.setup.period > 0 ? json(T) : json(nullptr)},
      {"length", s.setup.length},
      {"propulsors", s.setup.propulsors},
      {"actuated_joints", s.setup.actuated_joints},
      {"tolerances", {{"force", s.setup.force_tolerance}, {"speed", s.setup.speed_tolerance}}},
      {"complete_cycles", s.partial ? 0 : s.cycles.size()},
      {"quasi_steady", s.quasi_steady()},
      {"cycles_to_quasi_steady", s.cycles_to_quasi_steady ? json(*s.cycles_to_quasi_steady) : json(nullptr)},
      {"averaged_cycles", {s.window_first + 1, s.window_last + 1}},
      {"speed", {{"mean", s.speed}, {"body_lengths_per_second", s.speed / s.setup.length}, {"min", s.speed_min},
                 {"max", s.speed_max}, {"fluctuation_percent", s.fluctuation_percent}, {"unit", "m/s"}}},
      {"total_force", s.total_force},
      {"propulsive_force", s.propulsive_force},
      {"force_unit", force_unit(d)},
      {"body_force", bodies},
      {"consumed_power", s.consumed_power},
      {"joint_power", s.joint_power},
      {"reference_power", s.reference_power},
      {"towing_power", opt(s.towing_power)},
      {"deformation_power", s.deformation_power},
      {"consumed_power_source", s.consumed_power_source},
      {"output_power", s.output_power},
      {"power_unit", power_unit(d)},
      {"froude_efficiency", opt(s.efficiency)},
      {"reynolds", s.reynolds},
      {"strouhal", opt(s.strouhal)},
      {"heading_change_deg", s.heading_change_deg},
      {"pushed_back", s.pushed_back},
      {"speed_crosses_zero", {{"time", opt(s.zero_crossing_time)}, {"periods", periods(s.zero_crossing_time)}}},
      {"back_at_start", {{"time", opt(s.back_at_start_time)}, {"periods", periods(s.back_at_start_time)}}},
      {"warnings", s.warnings},
      {"cycles", cycles},
  };
}

namespace {

struct Row {
  std::string label;
  std::vector<std::string> values;
};

std::vector<Row> rows_of(const std::vector<Summary>& runs) {
  std::vector<Row> rows;
  const auto add = [&](const std::string& label, auto value) {
    Row r{label, {}};
    for (const auto& s : runs) r.values.push_back(value(s));
    rows.push_back(std::move(r));
  };
  const int d = runs.front().setup.dimension;
  const std::string fu = force_unit(d), pu = power_unit(d);
  const auto when = [](const Summary& s, const std::optional<double>& v) {
    const double T = s.setup.period;
    if (!v) return std::string(s.pushed_back ? "not by the end" : "-");
    return number(*v, "%.4g") + " s" + (T > 0 ? " (" + number(*v / T, "%.3g") + " T)" : std::string());
  };
  add("case", [](const Summary& s) { return s.setup.name; });
  add("complete cycles", [](const Summary& s) {
    return s.partial ? std::string("0 (shorter than a period)") : std::to_string(s.cycles.size());
  });
  add("cycles to quasi-steady", [](const Summary& s) {
    return s.cycles_to_quasi_steady ? std::to_string(*s.cycles_to_quasi_steady) : std::string("not reached");
  });
  add("cycles averaged", [](const Summary& s) {
    return s.partial ? std::string("none: the whole run") : std::to_string(s.window_first + 1) + "-" + std::to_string(s.window_last + 1);
  });
  add("mean speed U (m/s)", [](const Summary& s) { return number(s.speed); });
  add("mean speed U (BL/s)", [](const Summary& s) { return number(s.speed / s.setup.length, "%.4g"); });
  add("speed fluctuation (% of U)", [](const Summary& s) { return number(s.fluctuation_percent, "%.3g"); });
  add("mean F_T (" + fu + ")", [](const Summary& s) { return number(s.total_force); });
  add("mean F_P (" + fu + ")", [](const Summary& s) { return number(s.propulsive_force); });
  add("consumed power P_c (" + pu + ")", [](const Summary& s) { return number(s.consumed_power); });
  if (std::any_of(runs.begin(), runs.end(), [](const Summary& s) { return s.towing_power.has_value(); }))
    add("towing power (" + pu + ")", [](const Summary& s) { return s.towing_power ? number(*s.towing_power) : "-"; });
  add("output power P_out (" + pu + ")", [](const Summary& s) { return number(s.output_power); });
  add("Froude efficiency (%)", [](const Summary& s) { return s.efficiency ? number(100 * *s.efficiency, "%.3g") : "-"; });
  add("Re", [](const Summary& s) { return number(s.reynolds, "%.4g"); });
  add("St", [](const Summary& s) { return s.strouhal ? number(*s.strouhal, "%.3g") : "-"; });
  add("heading change (deg)", [](const Summary& s) { return number(s.heading_change_deg, "%.3g"); });
  if (std::any_of(runs.begin(), runs.end(), [](const Summary& s) { return s.pushed_back; })) {
    add("speed crosses zero", [&](const Summary& s) { return when(s, s.zero_crossing_time); });
    add("back at start", [&](const Summary& s) { return when(s, s.back_at_start_time); });
  }
  // Every body's mean force along the axis, by name over all runs.
  std::vector<std::string> names;
  for (const auto& s : runs)
    for (const auto& b : s.setup.bodies)
      if (std::find(names.begin(), names.end(), b) == names.end()) names.push_back(b);
  for (const auto& b : names)
    add("mean F " + b + " (" + fu + ")", [&](const Summary& s) {
      const auto it = std::find(s.setup.bodies.begin(), s.setup.bodies.end(), b);
      if (it == s.setup.bodies.end()) return std::string("-");
      return number(s.body_force_along[it - s.setup.bodies.begin()]);
    });
  return rows;
}

}  // namespace

std::string markdown(const std::vector<Summary>& runs) {
  std::ostringstream out;
  out << "| |";
  for (const auto& s : runs) out << ' ' << s.run << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < runs.size(); ++i) out << "---|";
  out << '\n';
  for (const auto& r : rows_of(runs)) {
    out << "| " << r.label << " |";
    for (const auto& v : r.values) out << ' ' << v << " |";
    out << '\n';
  }
  return out.str();
}

std::string summary_csv(const std::vector<Summary>& runs) {
  std::ostringstream out;
  out << "run,case,complete_cycles,cycles_to_quasi_steady,first_cycle,last_cycle,U,U_BL,fluctuation_percent,F_T,F_P,"
         "P_c,P_out,froude_efficiency,Re,St,heading_change_deg,speed_crosses_zero,back_at_start\n";
  const auto opt = [](const std::optional<double>& v) { return v ? number(*v, "%.10g") : std::string(); };
  for (const auto& s : runs) {
    out << s.run << ',' << s.setup.name << ',' << (s.partial ? 0 : s.cycles.size()) << ','
        << (s.cycles_to_quasi_steady ? std::to_string(*s.cycles_to_quasi_steady) : "") << ',' << s.window_first + 1 << ','
        << s.window_last + 1;
    for (double v : {s.speed, s.speed / s.setup.length, s.fluctuation_percent, s.total_force, s.propulsive_force,
                     s.consumed_power, s.output_power})
      out << ',' << number(v, "%.10g");
    out << ',' << opt(s.efficiency) << ',' << number(s.reynolds, "%.10g") << ',' << opt(s.strouhal) << ','
        << number(s.heading_change_deg, "%.10g") << ',' << opt(s.zero_crossing_time) << ',' << opt(s.back_at_start_time)
        << '\n';
  }
  return out.str();
}

std::string cycles_csv(const Summary& s) {
  std::ostringstream out;
  const std::string fu = force_unit(s.setup.dimension), pu = power_unit(s.setup.dimension);
  out << "cycle,start,end,U,F_T,F_P,P_joints,P_reference,P_out";
  for (const auto& b : s.setup.bodies) out << ',' << b << ".F";
  out << ",force_steady,speed_steady\n# -,s,s,m/s," << fu << ',' << fu << ',' << pu << ',' << pu << ',' << pu;
  for (std::size_t b = 0; b < s.setup.bodies.size(); ++b) out << ',' << fu;
  out << ",-,-\n";
  for (const auto& c : s.cycles) {
    out << c.index + 1;
    for (double v : {c.start, c.end, c.speed, c.total_force, c.propulsive_force, c.consumed_power, c.reference_power,
                     c.output_power})
      out << ',' << number(v, "%.10g");
    for (double f : c.body_force) out << ',' << number(f, "%.10g");
    out << ',' << c.force_steady << ',' << c.speed_steady << '\n';
  }
  return out.str();
}

}  // namespace fish::post
