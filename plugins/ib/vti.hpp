// VTK XML ImageData (.vti) writer: point data on a uniform grid, Float32, each array one
// zlib-compressed block in the appended raw section (UInt64 headers), as ParaView and fishpost
// read it. The same arrays give the same bytes.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace fish::ib {

struct VtiArray {
  std::string name;
  int components = 1;
  std::vector<float> values;  // point-major: components per point, x fastest
};

// points: samples per axis (1 on the axes a 2D file lacks); returns false when the file cannot be
// written (error says why; no partial file is left).
bool write_vti(const std::string& path, std::array<int, 3> points, std::array<double, 3> origin, double spacing,
               const std::vector<VtiArray>& arrays, std::string* error);

}  // namespace fish::ib
