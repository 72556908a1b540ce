// Synthetic inputs for the post-processing tests: series with known signals, and VTK ImageData
// files written as the ib backend will (appended raw, zlib-compressed, UInt64 headers) or ascii.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fish/post/image_data.hpp"
#include "fish/post/series.hpp"

namespace fish::post::test {

// A series sampled every dt on [0, end], each column a function of t (absent columns: 0, and the
// quaternion the identity).
inline Series make_series(double end, double dt, const std::vector<std::string>& bodies,
                          const std::vector<std::string>& joints,
                          const std::map<std::string, std::function<double(double)>>& signals) {
  Series s;
  s.file = "synthetic/series.csv";
  s.names = {"t", "ref.x", "ref.y", "ref.z", "ref.qw", "ref.qx", "ref.qy", "ref.qz", "ref.vx", "ref.vy", "ref.vz"};
  for (const auto& b : bodies)
    for (const char* c : {".Fx", ".Fy", ".Fz", ".Mx", ".My", ".Mz"}) s.names.push_back(b + c);
  for (const auto& j : joints)
    for (const char* c : {".angle", ".rate", ".acceleration", ".torque", ".power"}) s.names.push_back(j + c);
  for (const auto& [name, f] : signals)  // any other column the test gives (ref.power.x, ...)
    if (std::find(s.names.begin(), s.names.end(), name) == s.names.end()) s.names.push_back(name);
  s.units.assign(s.names.size(), "-");
  s.columns.assign(s.names.size(), {});
  const long rows = std::lround(end / dt);
  for (long r = 0; r <= rows; ++r) {
    const double t = r * dt;
    for (std::size_t c = 0; c < s.names.size(); ++c) {
      const auto it = signals.find(s.names[c]);
      s.columns[c].push_back(c == 0 ? t : it != signals.end() ? it->second(t) : s.names[c] == "ref.qw" ? 1.0 : 0.0);
    }
  }
  return s;
}

// Writes fields (all point data of one grid) as .vti: compressed appended raw, or ascii.
inline void write_vti(const std::filesystem::path& file, const std::map<std::string, Field>& fields, bool compressed) {
  const Field& g = fields.begin()->second;
  std::ofstream out(file, std::ios::binary);
  out.precision(17);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\""
      << (compressed ? " header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\"" : "") << ">\n"
      << "<ImageData WholeExtent=\"0 " << g.size[0] - 1 << " 0 " << g.size[1] - 1 << " 0 " << g.size[2] - 1
      << "\" Origin=\"" << g.origin[0] << ' ' << g.origin[1] << ' ' << g.origin[2] << "\" Spacing=\"" << g.spacing[0]
      << ' ' << g.spacing[1] << ' ' << g.spacing[2] << "\">\n<Piece Extent=\"0 " << g.size[0] - 1 << " 0 "
      << g.size[1] - 1 << " 0 " << g.size[2] - 1 << "\">\n<PointData>\n";
  std::string appended;
  for (const auto& [name, f] : fields) {
    out << "<DataArray type=\"Float32\" Name=\"" << name << "\" NumberOfComponents=\"" << f.components << "\" format=\""
        << (compressed ? "appended\" offset=\"" + std::to_string(appended.size()) + "\">" : "ascii\">");
    if (compressed) {
      std::vector<float> v(f.values.begin(), f.values.end());
      const uLong plain = v.size() * sizeof(float);
      uLongf packed = compressBound(plain);
      std::string block(packed, '\0');
      compress(reinterpret_cast<Bytef*>(block.data()), &packed, reinterpret_cast<const Bytef*>(v.data()), plain);
      block.resize(packed);
      const std::uint64_t header[4] = {1, plain, plain, packed};
      appended.append(reinterpret_cast<const char*>(header), sizeof header);
      appended += block;
    } else {
      for (double x : f.values) out << x << ' ';
    }
    out << "</DataArray>\n";
  }
  out << "</PointData>\n</Piece>\n</ImageData>\n";
  if (compressed) out << "<AppendedData encoding=\"raw\">_" << appended << "\n</AppendedData>\n";
  out << "</VTKFile>\n";
}

// A grid of n[0] x n[1] x n[2] points over [lo, hi] with f(x, y, z) -> components values.
inline Field sampled(std::array<int, 3> n, std::array<double, 3> lo, std::array<double, 3> hi, int components,
                     const std::function<std::vector<double>(double, double, double)>& f) {
  Field out;
  out.size = n, out.origin = lo, out.components = components;
  for (int a = 0; a < 3; ++a) out.spacing[a] = n[a] > 1 ? (hi[a] - lo[a]) / (n[a] - 1) : 1;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const auto v = f(lo[0] + i * out.spacing[0], lo[1] + j * out.spacing[1], lo[2] + k * out.spacing[2]);
        out.values.insert(out.values.end(), v.begin(), v.end());
      }
  return out;
}

}  // namespace fish::post::test
