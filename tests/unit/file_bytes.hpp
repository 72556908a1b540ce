// A file's whole contents, byte for byte, for tests that compare what a run wrote ("" when it
// cannot be read: the comparison that follows then fails, naming what was expected).
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fish::test {

inline std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace fish::test
