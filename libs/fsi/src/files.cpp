#include "fish/fsi/files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "fish/case/diagnostic.hpp"
#include "fish/case/run_files.hpp"
#include "fish/fsi/run.hpp"
#include "fish/fsi/series.hpp"

namespace fish::fsi {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    errno = 0;
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    if (!f) {
      const cases::WriteError error = cases::write_error(tmp, true);
      std::error_code ignored;
      fs::remove(tmp, ignored);  // a torn temporary would only take more of a full disk
      throw error;
    }
  }
  fs::rename(tmp, file);
}

const FolderLock::Kind FolderLock::run{run_files::lock, "run folder", "fishrun", "SIGINT stops it after a checkpoint"};
const FolderLock::Kind FolderLock::study{".fishopt.lock", "study folder", "fishopt",
                                         "SIGINT stops it with its finished evaluations journaled"};

FolderLock::FolderLock(const fs::path& folder, const Kind& kind) {
  const fs::path file = folder / kind.file;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FolderError("cannot open " + file.string() + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char holder[32] = {};
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) throw FolderError("cannot lock " + file.string() + ": " + std::strerror(error));
    const std::string pid = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : std::string("unknown");
    throw FolderError(std::string("the ") + kind.folder + " '" + folder.string() + "' is being written by another " +
                      kind.command + " (pid " + pid.substr(0, pid.find('\n')) + "): wait for it to end, or stop it (" +
                      kind.stop + ")");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the pid; only the message of a second run would lack it.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

std::string pvd_text(const std::vector<Frame>& frames) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const Frame& f : frames)
    for (std::size_t part = 0; part < f.files.size(); ++part)
      s += "<DataSet timestep=\"" + format_number(f.time) + "\" group=\"\" part=\"" + std::to_string(part) + "\" file=\"" +
           f.files[part] + "\"/>\n";
  return s + "</Collection>\n</VTKFile>\n";
}

}  // namespace fish::fsi
