// A write refused by the system, for tests: a file-size limit (RLIMIT_FSIZE) stands in for a full
// disk (the same failed write, EFBIG "File too large" for ENOSPC), with SIGXFSZ ignored so that the
// write fails instead of killing the test. The limit and the signal's handler are put back at the
// end of the scope.
#pragma once

#include <sys/resource.h>

#include <csignal>
#include <cstdint>

namespace fish::test {

class FileSizeLimit {
 public:
  explicit FileSizeLimit(std::uintmax_t bytes) : handler_(std::signal(SIGXFSZ, SIG_IGN)) {
    ok_ = ::getrlimit(RLIMIT_FSIZE, &before_) == 0;
    rlimit limit = before_;
    limit.rlim_cur = static_cast<rlim_t>(bytes);
    ok_ = ok_ && ::setrlimit(RLIMIT_FSIZE, &limit) == 0;
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &before_);
    std::signal(SIGXFSZ, handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  bool ok() const { return ok_; }  // the limit is in force

 private:
  rlimit before_{};
  void (*handler_)(int);
  bool ok_ = false;
};

}  // namespace fish::test
