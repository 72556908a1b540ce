#include "fish/fsi/series.hpp"

#include <charconv>
#include <stdexcept>

#include "fish/mbd/dynamics.hpp"

namespace fish::fsi {

std::string format_number(double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

std::vector<Column> series_columns(const mbd::Model& model, int dimension, bool body_power) {
  // 2D quantities are per metre of depth: N -> N/m, N m -> N, kg m/s -> kg/s, ...
  const bool planar = dimension == 2;
  auto unit = [planar](const char* three_d, const char* two_d) { return std::string(planar ? two_d : three_d); };
  std::vector<Column> c{{"t", "s"}};
  for (const char* a : {"x", "y", "z"}) c.push_back({std::string("ref.") + a, "m"});
  for (const char* a : {"qw", "qx", "qy", "qz"}) c.push_back({std::string("ref.") + a, "-"});
  for (const char* a : {"vx", "vy", "vz"}) c.push_back({std::string("ref.") + a, "m/s"});
  for (const char* a : {"wx", "wy", "wz"}) c.push_back({std::string("ref.") + a, "rad/s"});
  // What the drive of the reference body's prescribed DOFs puts in, per earth axis and for the
  // rotation (a heaving foil, the cupping fin's peduncle and its tow; mbd::reference_power).
  for (const char* a : {"x", "y", "z", "rotation"}) c.push_back({std::string("ref.power.") + a, unit("W", "W/m")});
  for (const mbd::Body& b : model.bodies) {
    for (const char* a : {"Fx", "Fy", "Fz"}) c.push_back({b.name + "." + a, unit("N", "N/m")});
    for (const char* a : {"Mx", "My", "Mz"}) c.push_back({b.name + "." + a, unit("N m", "N")});
    if (body_power)
      for (const char* a : {"power", "deformation_power"}) c.push_back({b.name + "." + a, unit("W", "W/m")});
  }
  for (int k = 1; k < model.size(); ++k) {
    if (model.bodies[k].joint.kind == mbd::JointKind::fixed) continue;
    const std::string& j = model.bodies[k].joint.name;
    c.push_back({j + ".angle", "rad"});
    c.push_back({j + ".rate", "rad/s"});
    c.push_back({j + ".acceleration", "rad/s^2"});
    c.push_back({j + ".torque", unit("N m", "N")});
    c.push_back({j + ".power", unit("W", "W/m")});
  }
  for (const char* a : {"px", "py", "pz"}) c.push_back({std::string("sys.") + a, unit("kg m/s", "kg/s")});
  for (const char* a : {"Lx", "Ly", "Lz"}) c.push_back({std::string("sys.") + a, unit("kg m^2/s", "kg m/s")});
  c.push_back({"sys.KE", unit("J", "J/m")});
  c.push_back({"coupling.iterations", "-"});
  c.push_back({"coupling.residual", "-"});
  return c;
}

SeriesWriter::SeriesWriter(std::ostream& out, const mbd::Model& model, int dimension, bool header, bool body_power)
    : out_(out), body_power_(body_power) {
  const auto columns = series_columns(model, dimension, body_power);
  columns_ = columns.size();
  if (!header) return;
  for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i].name;
  out_ << "\n#";
  for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : " ") << columns[i].unit;
  out_ << '\n';
}

void SeriesWriter::write(double t, const mbd::Model& model, const mbd::Data& data, const mbd::State& state,
                         const std::vector<fish_wrench>& loads, int iterations, double residual, const BodyPower& power) {
  std::vector<double> row{t};
  for (int i = 0; i < 3; ++i) row.push_back(state.position[i]);
  const mbd::Quat q = state.orientation.normalized();
  row.insert(row.end(), {q.w(), q.x(), q.y(), q.z()});
  const mbd::Vec6 v = mbd::earth_twist(data, 0);
  for (int i = 0; i < 6; ++i) row.push_back(v[i]);
  const mbd::ReferencePower drive = mbd::reference_power(model, data);
  row.insert(row.end(), {drive.translation[0], drive.translation[1], drive.translation[2], drive.rotation});
  if (loads.size() != model.bodies.size()) throw std::invalid_argument("series: one load per body expected");
  if (body_power_ && power.size() != model.bodies.size()) throw std::invalid_argument("series: one power per body expected");
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const fish_wrench& w = loads[k];
    row.insert(row.end(), w.force, w.force + 3);
    row.insert(row.end(), w.moment, w.moment + 3);
    if (body_power_) row.insert(row.end(), power[k].begin(), power[k].end());
  }
  for (int k = 1; k < model.size(); ++k)
    if (model.bodies[k].joint.kind != mbd::JointKind::fixed)
      row.insert(row.end(), {data.angle[k], data.rate[k], data.angular_acceleration[k], data.torque[k],
                           data.torque[k] * data.rate[k]});
  const mbd::Momentum p = mbd::momentum(model, data);
  for (int i = 0; i < 3; ++i) row.push_back(p.linear[i]);
  for (int i = 0; i < 3; ++i) row.push_back(p.angular[i]);
  row.push_back(mbd::kinetic_energy(model, data));
  row.push_back(iterations);
  row.push_back(residual);
  if (row.size() != columns_) throw std::logic_error("series: row and header differ in length");
  for (std::size_t i = 0; i < row.size(); ++i) out_ << (i ? "," : "") << format_number(row[i]);
  out_ << '\n';
}

}  // namespace fish::fsi
