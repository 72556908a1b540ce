// A VTK XML file's raw appended section read back, as the point .vtp's binary encoding writes it
// (plugins/common/point_vtp.hpp): each DataArray tag in the file's order with the block at the
// offset it names (a UInt64 byte count, then the bytes). Tests compare the blocks' values.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fish::test {

struct AppendedArray {
  std::string tag;  // the DataArray's start tag, "<DataArray ... />"
  std::uint64_t offset = 0;
  std::vector<unsigned char> bytes;
};

// The arrays, and in end the offset just past the last block (the appended section's length
// where the blocks follow each other). A block that runs past the section fails the test.
inline std::vector<AppendedArray> appended_arrays(const std::string& file, std::uint64_t* end = nullptr) {
  std::vector<AppendedArray> out;
  const std::size_t section = file.find("<AppendedData encoding=\"raw\">");
  EXPECT_NE(section, std::string::npos) << "no raw <AppendedData>";
  if (section == std::string::npos) return out;
  const std::size_t data = file.find('_', section) + 1, close = file.rfind("\n</AppendedData>");
  EXPECT_NE(close, std::string::npos);
  if (close == std::string::npos || close < data) return out;
  for (std::size_t t = file.find("<DataArray "); t < section; t = file.find("<DataArray ", t + 1)) {
    AppendedArray a;
    a.tag = file.substr(t, file.find('>', t) + 1 - t);
    const std::size_t at = a.tag.find("offset=\"");
    EXPECT_NE(at, std::string::npos) << a.tag;
    if (at == std::string::npos) return out;
    a.offset = std::stoull(a.tag.substr(at + 8));
    std::uint64_t bytes = 0;
    const std::uint64_t length = close - data;
    EXPECT_LE(a.offset + sizeof bytes, length) << a.tag;
    if (a.offset + sizeof bytes > length) return out;
    std::memcpy(&bytes, file.data() + data + a.offset, sizeof bytes);
    EXPECT_LE(a.offset + sizeof bytes + bytes, length) << a.tag;
    if (a.offset + sizeof bytes + bytes > length) return out;
    const auto* first = reinterpret_cast<const unsigned char*>(file.data() + data + a.offset + sizeof bytes);
    a.bytes.assign(first, first + bytes);
    if (end) *end = a.offset + sizeof bytes + bytes;
    out.push_back(std::move(a));
  }
  return out;
}

// A block's values, T a number type or an array of them.
template <typename T>
std::vector<T> values_of(const std::vector<unsigned char>& bytes) {
  EXPECT_EQ(bytes.size() % sizeof(T), 0u);
  std::vector<T> v(bytes.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), bytes.data(), v.size() * sizeof(T));
  return v;
}

}  // namespace fish::test
