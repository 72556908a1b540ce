#include "fish/post/image_data.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include <pugixml.hpp>

#include "fish/case/diagnostic.hpp"

namespace fish::post {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& message) {
  throw cases::InputError({file.string(), 0, 0}, "", message);
}

std::vector<unsigned char> base64_decode(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> out;
  unsigned buffer = 0;
  int bits = 0;
  for (char ch : text) {
    const auto p = alphabet.find(ch);
    if (p == std::string::npos) continue;  // whitespace and '=' padding
    buffer = (buffer << 6) | static_cast<unsigned>(p);
    bits += 6;
    if (bits >= 8) bits -= 8, out.push_back(static_cast<unsigned char>((buffer >> bits) & 0xFF));
  }
  return out;
}

std::size_t type_size(const std::string& type) {
  if (type == "Float64" || type == "Int64" || type == "UInt64") return 8;
  if (type == "Float32" || type == "Int32" || type == "UInt32") return 4;
  if (type == "Int16" || type == "UInt16") return 2;
  if (type == "Int8" || type == "UInt8") return 1;
  return 0;
}

double value_of(const unsigned char* p, const std::string& type) {
  const auto get = [p](auto v) { std::memcpy(&v, p, sizeof v); return static_cast<double>(v); };
  if (type == "Float64") return get(double{});
  if (type == "Float32") return get(float{});
  if (type == "Int64") return get(std::int64_t{});
  if (type == "UInt64") return get(std::uint64_t{});
  if (type == "Int32") return get(std::int32_t{});
  if (type == "UInt32") return get(std::uint32_t{});
  if (type == "Int16") return get(std::int16_t{});
  if (type == "UInt16") return get(std::uint16_t{});
  if (type == "Int8") return get(std::int8_t{});
  return get(std::uint8_t{});
}

struct Reader {
  std::filesystem::path file;
  bool compressed = false;
  std::size_t header = 4;  // UInt32 or UInt64

  std::uint64_t header_word(const unsigned char* p) const {
    if (header == 8) { std::uint64_t v; std::memcpy(&v, p, 8); return v; }
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }

  // A block of binary data as VTK writes it: [bytes] data, or compressed
  // [blocks, block size, last block size, compressed sizes...] then the blocks.
  // header_bytes/data_bytes are separate for inline compressed base64 (encoded apart).
  std::vector<unsigned char> inflate(const unsigned char* p, std::size_t available) const {
    if (!compressed) {
      if (available < header) fail(file, "truncated data block");
      const std::uint64_t n = header_word(p);
      if (available < header + n) fail(file, "truncated data block");
      return {p + header, p + header + n};
    }
    if (available < 3 * header) fail(file, "truncated compressed block header");
    const std::uint64_t blocks = header_word(p), block = header_word(p + header), last = header_word(p + 2 * header);
    std::size_t offset = (3 + blocks) * header;
    if (available < offset) fail(file, "truncated compressed block header");
    std::vector<unsigned char> out;
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t size = header_word(p + (3 + b) * header);
      const std::uint64_t plain = (b + 1 == blocks && last != 0) ? last : block;
      if (available < offset + size) fail(file, "truncated compressed block");
      const std::size_t at = out.size();
      out.resize(at + plain);
      uLongf length = plain;
      if (uncompress(out.data() + at, &length, p + offset, size) != Z_OK || length != plain)
        fail(file, "a compressed block does not inflate (not zlib data?)");
      offset += size;
    }
    return out;
  }
};

}  // namespace

ImageData read_vti(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot read the field file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();

  // Appended raw data is not XML: parse what comes before it, find the data after its '_'.
  std::string xml = bytes;
  std::size_t appended = std::string::npos;
  bool appended_base64 = false;
  if (const auto tag = bytes.find("<AppendedData"); tag != std::string::npos) {
    const auto close = bytes.find('>', tag);
    const auto underscore = bytes.find('_', close);
    if (close == std::string::npos || underscore == std::string::npos) fail(file, "malformed <AppendedData>");
    appended_base64 = bytes.substr(tag, close - tag).find("base64") != std::string::npos;
    appended = underscore + 1;
    xml = bytes.substr(0, tag) + "</VTKFile>";
  }
  pugi::xml_document doc;
  if (const auto parsed = doc.load_buffer(xml.data(), xml.size()); !parsed)
    fail(file, std::string("not an XML file: ") + parsed.description());
  const pugi::xml_node root = doc.child("VTKFile");
  if (std::string(root.attribute("type").value()) != "ImageData") fail(file, "not VTK ImageData (expected <VTKFile type=\"ImageData\">)");
  if (std::string(root.attribute("byte_order").as_string("LittleEndian")) != "LittleEndian") fail(file, "big-endian files are not read");
  Reader reader{file};
  const std::string compressor = root.attribute("compressor").as_string();
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor") fail(file, "compressor " + compressor + " is not read (only zlib)");
  reader.compressed = !compressor.empty();
  reader.header = std::string(root.attribute("header_type").as_string("UInt32")) == "UInt64" ? 8 : 4;

  const pugi::xml_node image = root.child("ImageData");
  std::array<int, 6> extent{};
  std::array<double, 3> origin{0, 0, 0}, spacing{1, 1, 1};
  {
    std::istringstream e(image.attribute("WholeExtent").value()), o(image.attribute("Origin").as_string("0 0 0")),
        s(image.attribute("Spacing").as_string("1 1 1"));
    for (int& v : extent) e >> v;
    for (double& v : origin) o >> v;
    for (double& v : spacing) s >> v;
    if (!e && !e.eof()) fail(file, "WholeExtent is not six integers");
    // In double: extents near the ints' ends would overflow an int's difference.
    double points = 1;
    for (int a = 0; a < 3; ++a) {
      if (extent[2 * a + 1] < extent[2 * a]) fail(file, "WholeExtent has an empty range on axis " + std::to_string(a));
      const double along = static_cast<double>(extent[2 * a + 1]) - extent[2 * a] + 1;
      if (along > (1 << 30)) fail(file, "WholeExtent spans more than 2^30 points on axis " + std::to_string(a));
      points *= along;
    }
    if (points > 1e11) fail(file, "WholeExtent spans more than 1e11 points, more than a frame fishkit writes");
    if (s.fail() || !std::all_of(spacing.begin(), spacing.end(), [](double v) { return std::isfinite(v) && v > 0; }))
      fail(file, std::string("Spacing is not three finite positive numbers (\"") + image.attribute("Spacing").value() + "\")");
    if (o.fail() || !std::all_of(origin.begin(), origin.end(), [](double v) { return std::isfinite(v); }))
      fail(file, std::string("Origin is not three finite numbers (\"") + image.attribute("Origin").value() + "\")");
  }
  std::vector<unsigned char> decoded_appended;
  if (appended != std::string::npos && appended_base64) {
    const auto end = bytes.find('<', appended);
    decoded_appended = base64_decode(bytes.substr(appended, end - appended));
  }
  ImageData out;
  const pugi::xml_node piece = image.child("Piece");
  for (const char* kind : {"PointData", "CellData"}) {
    const bool cells = std::string(kind) == "CellData";
    Field grid;
    for (int a = 0; a < 3; ++a) {
      const int points = extent[2 * a + 1] - extent[2 * a] + 1;
      grid.size[a] = cells ? std::max(1, points - 1) : points;
      grid.spacing[a] = spacing[a];
      grid.origin[a] = origin[a] + spacing[a] * extent[2 * a] + (cells && points > 1 ? spacing[a] / 2 : 0);
    }
    for (const pugi::xml_node array : piece.child(kind).children("DataArray")) {
      Field f = grid;
      const std::string name = array.attribute("Name").value(), type = array.attribute("type").value(),
                        format = array.attribute("format").as_string("ascii");
      f.components = array.attribute("NumberOfComponents").as_int(1);
      const std::size_t count = f.samples() * f.components, size = type_size(type);
      if (size == 0) fail(file, "array '" + name + "': type '" + type + "' is not read");
      if (format == "ascii") {
        std::istringstream values(array.child_value());
        double v;
        while (values >> v) f.values.push_back(v);
        if (!values.eof())
          fail(file, "array '" + name + "': value " + std::to_string(f.values.size() + 1) + " is not a number");
      } else {
        std::vector<unsigned char> data;
        if (format == "binary") {
          const std::string text = array.child_value();
          if (!reader.compressed) {
            const auto raw = base64_decode(text);
            data = reader.inflate(raw.data(), raw.size());
          } else {
            // VTK encodes the compressed header and the blocks apart: decode the first 4 words
            // to learn the header's length, then the whole header, then the rest.
            const std::size_t first = ((3 * reader.header + 2) / 3) * 4;
            const auto head = base64_decode(text.substr(0, first));
            const std::uint64_t blocks = reader.header_word(head.data());
            const std::size_t header_text = (((3 + blocks) * reader.header + 2) / 3) * 4;
            auto all = base64_decode(text.substr(0, header_text));
            const auto rest = base64_decode(text.substr(header_text));
            all.resize((3 + blocks) * reader.header);
            all.insert(all.end(), rest.begin(), rest.end());
            data = reader.inflate(all.data(), all.size());
          }
        } else if (format == "appended") {
          if (appended == std::string::npos) fail(file, "array '" + name + "' is appended but the file has no <AppendedData>");
          const std::size_t offset = array.attribute("offset").as_ullong();
          if (appended_base64) {
            if (offset > decoded_appended.size()) fail(file, "array '" + name + "': offset past the data");
            data = reader.inflate(decoded_appended.data() + offset, decoded_appended.size() - offset);
          } else {
            if (appended + offset > bytes.size()) fail(file, "array '" + name + "': offset past the end of the file");
            data = reader.inflate(reinterpret_cast<const unsigned char*>(bytes.data()) + appended + offset,
                                  bytes.size() - appended - offset);
          }
        } else {
          fail(file, "array '" + name + "': format '" + format + "' is not read");
        }
        if (data.size() != count * size)
          fail(file, "array '" + name + "': " + std::to_string(data.size()) + " bytes, " +
                         (data.size() < count * size ? "fewer" : "more") + " than the grid's " + std::to_string(f.samples()) +
                         " samples of " + std::to_string(f.components) + " " + type + " take (" +
                         std::to_string(count * size) + ")");
        f.values.resize(count);
        for (std::size_t i = 0; i < count; ++i) f.values[i] = value_of(data.data() + i * size, type);
      }
      if (f.values.size() != count)
        fail(file, "array '" + name + "': " + std::to_string(f.values.size()) + " values, expected " + std::to_string(count));
      out[name] = std::move(f);
    }
  }
  return out;
}

}  // namespace fish::post
