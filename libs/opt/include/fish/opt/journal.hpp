// opt/journal.jsonl: one JSON line per finished evaluation, each appended (O_APPEND) and flushed
// to the disk, so that a crash leaves complete lines and at most one cut short; reading drops that
// one and truncates the file back to the last complete line. An append that fails part way (a full
// disk) takes its part back and throws, so that the lines after it start on a line of their own.
#pragma once

#include <filesystem>
#include <mutex>
#include <vector>

#include <nlohmann/json.hpp>

namespace fish::opt {

class Journal {
 public:
  explicit Journal(std::filesystem::path file) : file_(std::move(file)) {}
  std::vector<nlohmann::json> read();  // a line that is not JSON: cases::InputError at FILE:LINE
  void append(const nlohmann::json& line);  // thread-safe; throws std::runtime_error
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::mutex mutex_;
};

}  // namespace fish::opt
