// series.csv of a run folder: one row per written step. Line 1 holds the column names, line 2
// (starting with '#') their units; numbers are written in the shortest form that reads back to the
// same double.
#pragma once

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
// load, earth frame, moment about the body origin); per revolute joint J.angle J.rate
// J.acceleration J.torque J.power; sys.px sys.py sys.pz sys.Lx sys.Ly sys.Lz sys.KE;
// coupling.iterations coupling.residual.
std::vector<Column> series_columns(const mbd::Model& model, int dimension);

class SeriesWriter {
 public:
  // header: write the two header lines first (false when appending to a resumed series).
  SeriesWriter(std::ostream& out, const mbd::Model& model, int dimension, bool header = true);
  // data: hybrid_dynamics at (state, t); loads: the backend's, one per body.
  void write(double t, const mbd::Model& model, const mbd::Data& data, const mbd::State& state,
             const std::vector<fish_wrench>& loads, int iterations, double residual);

 private:
  std::ostream& out_;
  std::size_t columns_;
};

// The shortest decimal that reads back to the same double (std::to_chars).
std::string format_number(double v);

}  // namespace fish::fsi
