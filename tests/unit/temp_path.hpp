// A name in the temporary folder that is this test process's own, so that two test runs on one
// machine (make test beside make test-sanitize, or two checkouts) do not write each other's files:
// a fixed name made a multi-start study of one run read a series the other was writing. What is
// made there is removed when the process exits (a crash leaves it, for a look).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace fish::test {

struct TempPaths {
  std::vector<std::filesystem::path> made;
  ~TempPaths() {
    for (const auto& p : made) {
      std::error_code ignored;
      std::filesystem::remove_all(p, ignored);
    }
  }
};
inline TempPaths temp_paths;

inline std::filesystem::path temp_path(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("fishkit_" + std::to_string(::getpid()) + "_" + name);
  temp_paths.made.push_back(p);
  return p;
}

// A fresh folder of that kind.
inline std::filesystem::path temp_folder(const std::string& name) {
  const std::filesystem::path dir = temp_path(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace fish::test
