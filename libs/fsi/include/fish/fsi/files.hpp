// Writing run-folder files so that a kill never leaves a torn one: a temporary name, then a rename
// (atomic on POSIX file systems); and the ParaView collection (.pvd) that lists a frame series.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fish/fsi/checkpoint.hpp"

namespace fish::fsi {

// Writes text to file.tmp and renames it to file.
void write_file_atomically(const std::filesystem::path& file, const std::string& text);

// A folder held by one command for as long as the object lives: an exclusive flock(2) on a lock
// file in it (RUN/.fishrun.lock, a study's OPT/.fishopt.lock; released by the kernel when the
// process ends, kill -9 included; the file stays, empty of meaning then). A second fishrun into
// the same run folder, or fishopt into the same study folder, which would remove or interleave
// the first's files, is refused with the holder's pid instead.
class FolderLock {
 public:
  // Whose folder: the lock file's name, and the words of the refusal.
  struct Kind {
    const char* file;     // in the folder
    const char* folder;   // "run folder"
    const char* command;  // "fishrun"
    const char* stop;     // how the holder is stopped without loss
  };
  static const Kind run, study;
  explicit FolderLock(const std::filesystem::path& folder, const Kind& kind = run);  // throws FolderError when held
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  int fd_ = -1;
};

// A VTK collection: one DataSet per file of each frame, timestep = the frame's time, part = the
// file's index within its frame.
std::string pvd_text(const std::vector<Frame>& frames);

}  // namespace fish::fsi
