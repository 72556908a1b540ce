// The commands' signal guard (apps/common/cli.cpp): which signals it catches, and what it leaves.
#include "cli.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <sstream>
#include <system_error>

namespace {

using Handler = void (*)(int);

Handler disposition(int sig) {
  struct sigaction now {};
  sigaction(sig, nullptr, &now);
  return now.sa_handler;
}

// Each signal with the disposition given, restored after the test.
class WithDisposition {
 public:
  WithDisposition(int sig, Handler h) : sig_(sig), old_(std::signal(sig, h)) {}
  ~WithDisposition() { std::signal(sig_, old_); }

 private:
  int sig_;
  Handler old_;
};

// A signal caught while the guard lives is remembered for the command's loop to poll, the
// process goes on, and the handler is the default again (a second signal stops the process).
TEST(SignalGuard, CatchesASignalOnceAndPutsTheHandlersBack) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    WithDisposition start(sig, SIG_DFL);
    {
      fish::cli::SignalGuard guard;
      EXPECT_EQ(fish::cli::received_signal(), 0);
      EXPECT_NE(disposition(sig), SIG_DFL) << sig;
      std::raise(sig);
      EXPECT_EQ(fish::cli::received_signal(), sig);
      EXPECT_EQ(disposition(sig), SIG_DFL) << "a second signal must stop the process";
    }
    EXPECT_EQ(disposition(sig), SIG_DFL);
  }
}

// A signal the command found ignored stays ignored (nohup's SIGHUP; the SIGINT a shell without
// job control gives the commands it starts in the background, so that a Control-C meant for the
// foreground leaves them running): raised, it neither stops the process nor is remembered.
TEST(SignalGuard, LeavesASignalThatWasIgnoredIgnored) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    WithDisposition start(sig, SIG_IGN);
    {
      fish::cli::SignalGuard guard;
      EXPECT_EQ(disposition(sig), SIG_IGN) << sig;
      std::raise(sig);
      EXPECT_EQ(fish::cli::received_signal(), 0) << sig;
    }
    EXPECT_EQ(disposition(sig), SIG_IGN) << sig;
  }
}

}  // namespace

// A filesystem error reads as the others do (it read "filesystem error: cannot create directories:
// Not a directory [run/x]"), with exit 1: the surroundings failed, not the input.
TEST(Guarded, AFilesystemErrorNamesWhatFailedItsPathAndWhy) {
  std::ostringstream err;
  const fish::cli::Log log("fishrun", err, false);
  const int code = fish::cli::guarded(log, err, []() -> int {
    throw std::filesystem::filesystem_error("cannot create directories", "afile/sub", std::make_error_code(std::errc::not_a_directory));
  });
  EXPECT_EQ(code, fish::cli::exit_failure);
  EXPECT_EQ(err.str(), "fishrun: error: cannot create directories 'afile/sub': Not a directory\n");
  std::ostringstream two;
  fish::cli::guarded(fish::cli::Log("fishrun", two, false), two, []() -> int {
    throw std::filesystem::filesystem_error("cannot rename", "a", "b", std::make_error_code(std::errc::permission_denied));
  });
  EXPECT_EQ(two.str(), "fishrun: error: cannot rename 'a' 'b': Permission denied\n");
}
