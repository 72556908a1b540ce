#include "fish/opt/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fish/case/diagnostic.hpp"

namespace fish::opt {

std::vector<nlohmann::json> Journal::read() {
  std::lock_guard lock(mutex_);
  std::vector<nlohmann::json> lines;
  std::ifstream in(file_, std::ios::binary);
  if (!in) return lines;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t at = 0, complete = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // cut short by a crash
    try {
      lines.push_back(nlohmann::json::parse(text.substr(at, end - at)));
    } catch (const nlohmann::json::parse_error& e) {
      throw cases::InputError({file_.string(), static_cast<int>(lines.size() + 1), 0}, "",
                              std::string("not a line fishopt wrote (not JSON: ") + e.what() + ")");
    }
    at = complete = end + 1;
  }
  if (complete < text.size()) std::filesystem::resize_file(file_, complete);
  return lines;
}

void Journal::append(const nlohmann::json& line) {
  const std::string text = line.dump() + "\n";
  std::lock_guard lock(mutex_);
  const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + file_.string() + ": " + std::strerror(errno));
  // A write cut short (a full disk) is taken back, so that the next line (another thread's, or a
  // resumed study's) does not follow a line without its end: the journal keeps whole lines only.
  // (A write may also take part of the line and leave the rest to the next call, whose failure
  // then says why.)
  const off_t before = ::lseek(fd, 0, SEEK_END);
  std::size_t done = 0;
  int error = 0;
  while (done < text.size() && error == 0) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n > 0) done += static_cast<std::size_t>(n);
    else if (n == 0) error = ENOSPC;
    else if (errno != EINTR) error = errno;
  }
  if (error != 0 && done > 0 && before >= 0) (void)::ftruncate(fd, before);
  if (error == 0 && ::fdatasync(fd) != 0) error = errno;
  ::close(fd);
  if (error != 0) throw std::runtime_error("cannot append to " + file_.string() + ": " + std::strerror(error));
}

}  // namespace fish::opt
