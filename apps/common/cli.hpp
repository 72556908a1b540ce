// What the four commands share: common options, --version text, logging, error reporting.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fish/backend/loader.hpp"
#include "fish/case/case.hpp"

namespace fish::cli {

// Exit codes of every command (DESIGN.md).
inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;  // a failure while running
inline constexpr int exit_usage = 2;    // bad input or usage

struct CommonOptions {
  bool quiet = false;
  std::vector<std::string> overrides;     // -s key=value
  std::vector<std::string> plugin_paths;  // --plugin-path DIR
};

// Adds -q, -s and --plugin-path; --help and --version are set up by make_app.
void add_common_options(CLI::App& app, CommonOptions& options);

// An App with the command's description and --version.
std::unique_ptr<CLI::App> make_app(const std::string& command, const std::string& description);

std::string version_text(const std::string& command);
// fishkit version, git hash, plugin ABI and the command line, for a run folder's meta.json.
nlohmann::json build_info(const std::string& command, const std::vector<std::string>& args);

// Messages on stderr, silenced by -q (errors are never silenced).
class Log {
 public:
  Log(std::string command, std::ostream& err, bool quiet) : command_(std::move(command)), err_(err), quiet_(quiet) {}
  void info(const std::string& message) const;
  void warning(const std::string& message) const;
  void error(const std::string& message) const;
  void set_quiet(bool q) { quiet_ = q; }

 private:
  std::string command_;
  std::ostream& err_;
  bool quiet_;
};

// Number checks for options that say what was wrong in the case language's words ("must be > 0
// (got -1)"; CLI11's own PositiveNumber prints its range's bound, 1.8e308, in full). `help`: the
// word after the option's type in --help ("POSITIVE"; empty for none).
CLI::Validator positive(const std::string& help = "POSITIVE");
CLI::Validator non_negative(const std::string& help = "NONNEGATIVE");
// A number >= 0, or word (e.g. --until's "end").
CLI::Validator non_negative_or(const std::string& word, const std::string& help = "");
// A whole number >= 0 that fits a long (CLI11 itself takes 99999999999999999999 as LONG_MAX).
CLI::Validator count(const std::string& help = "");

// Parses args (without the program name); returns -1 to go on, or the exit code to return
// (0 after --help/--version, 2 after a usage error). Help and version go to out.
int parse(CLI::App& app, const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Runs body, turning exceptions into messages and exit codes: input errors 2, run failures 1.
int guarded(const Log& log, std::ostream& err, const std::function<int()>& body);

// SIGINT, SIGTERM and SIGHUP while a guard lives, each unless it is ignored when the guard is made
// (nohup's SIGHUP; the SIGINT of a command a script runs in the background): remembered
// (received_signal() gives the signal's number, 0 for none) for the command's loop to poll, so
// that it can stop where nothing is lost. The handler puts the default back, so a second signal
// stops the process at once. The guard restores the handlers it found when it goes.
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  void (*int_)(int);
  void (*term_)(int);
  void (*hup_)(int);
};
int received_signal();

// The plugins on the search path (user folders first).
backend::Registry discover_plugins(const CommonOptions& options);

// Loads a case with the common options and the plugins' schemas.
cases::Case load_case(const std::string& file, const CommonOptions& options, const backend::Registry& registry,
                      const std::optional<std::string>& backend = std::nullopt);


}  // namespace fish::cli
