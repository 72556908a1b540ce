// Input errors that point at the source: file:line:col: key.path: message
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace fish::cases {

// A place in an input file; line and column are 1-based (0 = unknown).
struct SourceMark {
  std::string file;
  int line = 0;
  int column = 0;
};

struct Diagnostic {
  SourceMark mark;
  std::string key_path;  // dotted, array items by index: bodies.1.mass; empty for the document
  std::string message;

  // "file:line:col: key.path: message" (parts that are unknown are left out).
  std::string format() const;
};

// Thrown for every problem with the input; carries one or more diagnostics.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  InputError(SourceMark mark, std::string key_path, std::string message);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// An output that could not be written (a full disk, a folder without write permission): a
// failure of the surroundings, not of the input nor of the program; the message names the file.
struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// "cannot write FILE", with the system's reason where errno holds a write's (a full disk: "No space
// left on device"), for a stream that failed just now; errno_cleared: errno was set to 0 before the
// stream was opened, so that any reason it holds is the stream's (a missing folder's too).
WriteError write_error(const std::filesystem::path& file, bool errno_cleared = false);

// A number as a message shows it, in printf's %g (six significant digits: "2", "0.3", "1e-05"),
// not std::to_string's "2.000000".
std::string shown(double v);

// Levenshtein distance; used for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate closest to word, if it is close enough to be a likely typo; else "".
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace fish::cases
