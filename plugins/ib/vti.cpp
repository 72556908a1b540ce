#include "vti.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>

#include <zlib.h>

#include "point_vtp.hpp"

namespace fish::ib {

bool write_vti(const std::string& path, std::array<int, 3> points, std::array<double, 3> origin, double spacing,
               const std::vector<VtiArray>& arrays, std::string* error) {
  // Compress every array first: the XML names each one's offset in the appended section.
  std::vector<std::vector<unsigned char>> blocks;
  std::uint64_t offset = 0;
  std::vector<std::uint64_t> offsets;
  const std::size_t count = static_cast<std::size_t>(points[0]) * points[1] * points[2];
  for (const VtiArray& a : arrays) {
    if (a.values.size() != count * static_cast<std::size_t>(a.components)) {
      if (error) *error = "field '" + a.name + "' has the wrong number of values";
      return false;
    }
    const uLong plain = static_cast<uLong>(a.values.size() * sizeof(float));
    uLongf size = compressBound(plain);
    std::vector<unsigned char> out(4 * sizeof(std::uint64_t) + size);
    if (compress2(out.data() + 4 * sizeof(std::uint64_t), &size, reinterpret_cast<const Bytef*>(a.values.data()), plain, 6) != Z_OK) {
      if (error) *error = "zlib failed on field '" + a.name + "'";
      return false;
    }
    const std::uint64_t header[4] = {1, plain, plain, size};
    std::memcpy(out.data(), header, sizeof header);
    out.resize(sizeof header + size);
    offsets.push_back(offset);
    offset += out.size();
    blocks.push_back(std::move(out));
  }
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    if (error) *error = fish::plugin::cannot_write(path);
    return false;
  }
  std::fprintf(f,
               "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
               "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n"
               "  <ImageData WholeExtent=\"0 %d 0 %d 0 %d\" Origin=\"%.17g %.17g %.17g\" Spacing=\"%.17g %.17g %.17g\">\n"
               "    <Piece Extent=\"0 %d 0 %d 0 %d\">\n      <PointData>\n",
               points[0] - 1, points[1] - 1, points[2] - 1, origin[0], origin[1], origin[2], spacing, spacing, spacing, points[0] - 1,
               points[1] - 1, points[2] - 1);
  for (std::size_t i = 0; i < arrays.size(); ++i)
    std::fprintf(f, "        <DataArray type=\"Float32\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"appended\" offset=\"%llu\"/>\n",
                 arrays[i].name.c_str(), arrays[i].components, static_cast<unsigned long long>(offsets[i]));
  std::fprintf(f, "      </PointData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n_");
  for (const auto& b : blocks) std::fwrite(b.data(), 1, b.size(), f);
  std::fprintf(f, "\n  </AppendedData>\n</VTKFile>\n");
  if (!fish::plugin::close_written(f)) {
    if (error) *error = fish::plugin::cannot_write(path);
    return fish::plugin::failed_frame(path);
  }
  return true;
}

}  // namespace fish::ib
