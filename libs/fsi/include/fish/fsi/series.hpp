// series.csv of a run folder: one row per written step. Line 1 holds the column names, line 2
// (starting with '#') their units; numbers are written in the shortest form that reads back to the
// same double.
#pragma once

#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "fish/backend.h"
#include "fish/mbd/data.hpp"

namespace fish::fsi {

struct Column {
  std::string name, unit;
};

// t; ref.x ref.y ref.z; ref.qw ref.qx ref.qy ref.qz; ref.vx ref.vy ref.vz; ref.wx ref.wy ref.wz
// (earth frame); ref.power.x ref.power.y ref.power.z ref.power.rotation (the drive of its
// prescribed DOFs, mbd::reference_power); per body B.Fx B.Fy B.Fz B.Mx B.My B.Mz (hydrodynamic
// load, earth frame, moment about the body origin) and, where the backend reports it (body_power,
// its power entry), B.power B.deformation_power (the body's power into the fluid and its
// deformation's part); per revolute joint J.angle J.rate J.acceleration J.torque J.power; sys.px
// sys.py sys.pz sys.Lx sys.Ly sys.Lz sys.KE; coupling.iterations coupling.residual.
std::vector<Column> series_columns(const mbd::Model& model, int dimension, bool body_power = false);

// Each body's power into the fluid and its deformation's part, as the backend's power entry gives.
using BodyPower = std::vector<std::array<double, 2>>;

class SeriesWriter {
 public:
  // header: write the two header lines first (false when appending to a resumed series).
  SeriesWriter(std::ostream& out, const mbd::Model& model, int dimension, bool header = true, bool body_power = false);
  // data: hybrid_dynamics at (state, t); loads: the backend's, one per body; power: one per body
  // when the writer was made with body_power, else ignored.
  void write(double t, const mbd::Model& model, const mbd::Data& data, const mbd::State& state,
             const std::vector<fish_wrench>& loads, int iterations, double residual, const BodyPower& power = {});

 private:
  std::ostream& out_;
  std::size_t columns_;
  bool body_power_;
};

// The shortest decimal that reads back to the same double (std::to_chars).
std::string format_number(double v);

}  // namespace fish::fsi
