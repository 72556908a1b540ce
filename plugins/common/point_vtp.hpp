// What the backends write as fields: a VTK PolyData file of points (a vertex cell each) with named
// 3-vector point data, as text (each number in the fewest digits that read back exactly,
// std::to_chars) or as binary; the per-body power file; and how a failed write is told.
#pragma once

#include <array>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace fish::plugin {

using Triple = std::array<double, 3>;

// "cannot write PATH", with the system's reason where the failed call left one in errno (a full
// disk: "No space left on device"); the caller zeroes errno before its writes.
inline std::string cannot_write(const std::string& path) {
  const int e = errno;
  return "cannot write " + path + (e != 0 ? std::string(" (") + std::strerror(e) + ")" : std::string());
}

// Closes a file written with stdio: false where a write or the close failed (a write's failure
// sets the stream's error flag and may leave fclose nothing to fail on).
inline bool close_written(std::FILE* f) {
  const bool written = !std::ferror(f);
  return std::fclose(f) == 0 && written;
}

// A failed frame file is removed, not left truncated for ParaView or fishpost (errno is kept).
inline bool failed_frame(const std::string& path) {
  const int e = errno;
  std::remove(path.c_str());
  errno = e;
  return false;
}

// Writes the numbers of one line, separated by separator, in the fewest digits that read back exactly
// (std::to_chars, shortest round trip: 0.1, not printf's 17-digit 0.10000000000000001; a frame of
// 55,867 points and their forces in 0.045 s against %.17g's 0.08 s, 2026-12-24).
template <typename... Numbers>
inline void write_line(std::FILE* f, char separator, Numbers... values) {
  char line[32 * sizeof...(values)];
  char* end = line;
  ((end = std::to_chars(end, line + sizeof line, values).ptr, *end++ = separator), ...);
  end[-1] = '\n';
  std::fwrite(line, 1, static_cast<std::size_t>(end - line), f);
}

// The frame's file name, dir/<stem>_NNNNNN.<extension>.
inline std::string frame_file(const char* dir, const char* stem, long long frame, const char* extension) {
  char name[96];
  std::snprintf(name, sizeof name, "/%s_%06lld.%s", stem, frame, extension);
  return std::string(dir) + name;
}

// The per-body power file fishpost's summary reads (header body,power,deformation_power): each
// body's power into the fluid and the part through its deformation (W; 2D: W/m), exact; a
// body without a figure gets 0. Returns false when the file cannot be written (none is left).
inline bool write_power_csv(const std::string& path, const std::vector<std::string>& bodies,
                            const std::vector<std::array<double, 2>>& power) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "body,power,deformation_power\n");
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const std::array<double, 2> p = k < power.size() ? power[k] : std::array<double, 2>{0, 0};
    std::fprintf(f, "%s,", bodies[k].c_str());
    write_line(f, ',', p[0], p[1]);
  }
  return close_written(f) || failed_frame(path);
}

// How a point .vtp holds its numbers: text, which a golden file can show, or binary in an
// appended section (raw, UInt64 byte counts), exact too. For the flexible pufferfish's 55,867
// panel forces (2026-12-25, best of 5): text 8.06 MB in 35-40 ms, binary 3.58 MB in 6 ms.
// Not compressed: zlib takes the file to 2.72 MB but in 86-97 ms, the doubles shrinking by 5 %.
enum class VtpEncoding { text, binary };

// Returns false when the file cannot be written (none is left).
inline bool write_point_vtp(const std::string& path, const std::vector<Triple>& points,
                            const std::vector<std::pair<const char*, std::vector<Triple>>>& arrays,
                            VtpEncoding encoding = VtpEncoding::text) {
  const std::size_t n = points.size();
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) connectivity[i] = static_cast<std::int64_t>(i), offsets[i] = static_cast<std::int64_t>(i + 1);
  // Binary, each array's block (its byte count, then its bytes) goes into the appended section at
  // the offset its XML tag names; in the file's order: the point data, the points, the cells.
  const bool binary = encoding == VtpEncoding::binary;
  std::vector<std::pair<const void*, std::uint64_t>> blocks;
  if (binary) {
    for (const auto& a : arrays) blocks.push_back({a.second.data(), a.second.size() * sizeof(Triple)});
    blocks.push_back({points.data(), n * sizeof(Triple)});
    blocks.push_back({connectivity.data(), n * sizeof(std::int64_t)});
    blocks.push_back({offsets.data(), n * sizeof(std::int64_t)});
  }
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::uint64_t offset = 0;  // the next array's block in the appended section
  std::size_t next = 0;
  // A DataArray's start tag (its Name and NumberOfComponents in attrs); true where its numbers
  // follow as text, which the caller writes and closes.
  const auto array = [&](const char* type, const std::string& attrs) {
    std::fprintf(f, "<DataArray type=\"%s\"%s format=\"%s\"", type, attrs.c_str(), binary ? "appended" : "ascii");
    if (!binary) return std::fprintf(f, ">\n"), true;
    std::fprintf(f, " offset=\"%llu\"/>\n", static_cast<unsigned long long>(offset));
    offset += sizeof(std::uint64_t) + blocks[next++].second;
    return false;
  };
  const auto triples = [&](const std::vector<Triple>& v) {
    for (const Triple& x : v) write_line(f, ' ', x[0], x[1], x[2]);
    std::fprintf(f, "</DataArray>\n");
  };
  const auto integers = [&](const std::vector<std::int64_t>& v) {
    for (std::int64_t i : v) write_line(f, ' ', i);
    std::fprintf(f, "</DataArray>\n");
  };
  std::fprintf(f, binary ? "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
                           "header_type=\"UInt64\">\n<PolyData>\n"
                         : "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n");
  std::fprintf(f,
               "<Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", n, n);
  std::fprintf(f, "<PointData Vectors=\"%s\">\n", arrays.empty() ? "" : arrays[0].first);
  for (const auto& [name, values] : arrays)
    if (array("Float64", std::string(" Name=\"") + name + "\" NumberOfComponents=\"3\"")) triples(values);
  std::fprintf(f, "</PointData>\n<Points>\n");
  if (array("Float64", " NumberOfComponents=\"3\"")) triples(points);
  std::fprintf(f, "</Points>\n<Verts>\n");
  if (array("Int64", " Name=\"connectivity\"")) integers(connectivity);
  if (array("Int64", " Name=\"offsets\"")) integers(offsets);
  std::fprintf(f, "</Verts>\n</Piece>\n</PolyData>\n");
  if (binary) {
    std::fprintf(f, "<AppendedData encoding=\"raw\">\n_");
    for (const auto& [data, bytes] : blocks) std::fwrite(&bytes, sizeof bytes, 1, f), std::fwrite(data, 1, bytes, f);
    std::fprintf(f, "\n</AppendedData>\n");
  }
  std::fprintf(f, "</VTKFile>\n");
  return close_written(f) || failed_frame(path);
}

}  // namespace fish::plugin
