// Helpers shared by the fsi tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace fish::fsi::test {

// An empty folder of its own for one test: under the temporary folder, named by the test file's
// prefix, this process and `name` (so that parallel ctest runs do not share it).
inline std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace fish::fsi::test
