#include "cli.hpp"

#include <muParser.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <csignal>
#include <signal.h>  // sigaction
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "fishkit_git_hash.hpp"  // FISHKIT_GIT_HASH, stamped at build time

namespace fish::cli {

namespace {
volatile std::sig_atomic_t last_signal = 0;
extern "C" void on_signal(int signal) {
  last_signal = signal;
  std::signal(signal, SIG_DFL);
}

// Catches sig unless it is ignored: a command started with a signal ignored (nohup's SIGHUP, the
// SIGINT a shell without job control gives its background commands, so that a Control-C meant for
// the foreground does not reach them) keeps ignoring it. Returns the disposition to restore.
void (*catch_unless_ignored(int sig))(int) {
  struct sigaction now {};
  if (sigaction(sig, nullptr, &now) == 0 && !(now.sa_flags & SA_SIGINFO) && now.sa_handler == SIG_IGN) return SIG_IGN;
  return std::signal(sig, on_signal);
}
}  // namespace

SignalGuard::SignalGuard() {
  last_signal = 0;
  int_ = catch_unless_ignored(SIGINT);
  term_ = catch_unless_ignored(SIGTERM);
  hup_ = catch_unless_ignored(SIGHUP);  // the terminal or the ssh session gone
}

SignalGuard::~SignalGuard() {
  std::signal(SIGINT, int_);
  std::signal(SIGTERM, term_);
  std::signal(SIGHUP, hup_);
}

int received_signal() { return static_cast<int>(last_signal); }

void add_common_options(CLI::App& app, CommonOptions& options) {
  app.add_flag("-q,--quiet", options.quiet, "No progress or log messages on stderr (errors still)");
  app.add_option("-s,--set", options.overrides,
                 "Override a case value before validation: key.path=value (repeatable), e.g. -s time.dt=1e-3")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  app.add_option("--plugin-path", options.plugin_paths,
                 "Search DIR for backend plugins first (repeatable); then FISHKIT_PLUGIN_PATH, "
                 "the build and the install folders")
      ->type_name("DIR")
      ->allow_extra_args(false);
}

std::string version_text(const std::string& command) {
  std::ostringstream s;
  s << command << " (fishkit) " << FISHKIT_VERSION << " (git " << FISHKIT_GIT_HASH << ")\n"
    << "backend plugin ABI " << FISH_BACKEND_ABI_VERSION << "\n"
    << "yaml-cpp " << FISHKIT_YAMLCPP_VERSION << ", nlohmann-json " << NLOHMANN_JSON_VERSION_MAJOR << '.'
    << NLOHMANN_JSON_VERSION_MINOR << '.' << NLOHMANN_JSON_VERSION_PATCH << ", valijson "
    << FISHKIT_VALIJSON_VERSION << ", muParser " << mu::ParserVersion << ", CLI11 " << CLI11_VERSION;
  return s.str();
}

nlohmann::json build_info(const std::string& command, const std::vector<std::string>& args) {
  std::string line = command;
  for (const auto& a : args) line += " " + a;
  return {{"fishkit", FISHKIT_VERSION}, {"git", FISHKIT_GIT_HASH}, {"abi", FISH_BACKEND_ABI_VERSION},
          {"command_line", line}};
}

std::unique_ptr<CLI::App> make_app(const std::string& command, const std::string& description) {
  auto app = std::make_unique<CLI::App>(description, command);
  app->set_version_flag("--version", version_text(command), "Print the fishkit, plugin ABI and library versions");
  app->get_formatter()->column_width(30);
  return app;
}

void Log::info(const std::string& message) const {
  if (!quiet_) err_ << command_ << ": " << message << '\n';
}
void Log::warning(const std::string& message) const {
  if (!quiet_) err_ << command_ << ": warning: " << message << '\n';
}
void Log::error(const std::string& message) const { err_ << command_ << ": error: " << message << '\n'; }

namespace {
// A number within bound, or (where word is not empty) that word as it is.
CLI::Validator number_check(const std::string& help, const std::string& bound, bool (*ok)(double), const std::string& word = "") {
  return CLI::Validator(
      [bound, ok, word](std::string& text) -> std::string {
        if (!word.empty() && text == word) return {};
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v))
          return "expected a number" + (word.empty() ? std::string() : " or '" + word + "'") + " (got " + text + ")";
        if (!std::isfinite(v)) return "infinite or NaN values are not allowed (got " + text + ")";
        // A subnormal: a figure divided by it overflows (--length 1e-320 made every figure per
        // body length infinite).
        if (v != 0 && std::abs(v) < std::numeric_limits<double>::min())
          return "below the smallest normal double, 2.2250738585072014e-308, in magnitude (got " + text + ")";
        return ok(v) ? std::string() : "must be " + bound + " (got " + text + ")";
      },
      help);
}
}  // namespace

CLI::Validator positive(const std::string& help) {
  return number_check(help, "> 0", [](double v) { return v > 0; });
}
CLI::Validator count(const std::string& help) {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc::result_out_of_range) return "must be at most " + std::to_string(std::numeric_limits<long>::max()) + " (got " + text + ")";
        if (ec != std::errc() || end != text.data() + text.size()) return "expected a whole number (got " + text + ")";
        return v >= 0 ? std::string() : "must be >= 0 (got " + text + ")";
      },
      help);
}
CLI::Validator non_negative(const std::string& help) {
  return number_check(help, ">= 0", [](double v) { return v >= 0; });
}
CLI::Validator non_negative_or(const std::string& word, const std::string& help) {
  return number_check(help, ">= 0", [](double v) { return v >= 0; }, word);
}

int parse(CLI::App& app, const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return exit_ok;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return exit_ok;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << '\n';
    return exit_ok;
  } catch (const CLI::ParseError& e) {
    err << app.get_name() << ": error: " << e.what() << "\n(see " << app.get_name() << " --help)\n";
    return exit_usage;
  }
  return -1;
}

namespace {
// A filesystem error as the others read, "cannot create directories 'run/x': Not a directory":
// libstdc++'s what() is "filesystem error: <what the call did>: <reason> [<path>]".
std::string described(const std::filesystem::filesystem_error& e) {
  std::string what = e.what();
  const std::string prefix = "filesystem error: ", reason = ": " + e.code().message();
  if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
  const std::size_t at = what.find(reason);
  if (at == std::string::npos) return e.what();
  std::string out = what.substr(0, at);
  for (const auto* p : {&e.path1(), &e.path2()})
    if (!p->empty()) out += " '" + p->string() + "'";
  return out + reason;
}
}  // namespace

int guarded(const Log& log, std::ostream& err, const std::function<int()>& body) {
  try {
    return body();
  } catch (const cases::InputError& e) {
    for (const auto& d : e.diagnostics()) err << d.format() << '\n';
    return exit_usage;
  } catch (const backend::PluginError& e) {
    log.error(e.what());
    return exit_usage;
  } catch (const backend::BackendError& e) {
    log.error(e.what());
    return exit_failure;
  } catch (const cases::WriteError& e) {  // a full disk, a folder not writable: not the program's fault
    log.error(e.what());
    return exit_failure;
  } catch (const std::filesystem::filesystem_error& e) {
    log.error(described(e));
    return exit_failure;
  } catch (const std::exception& e) {
    log.error(std::string("internal error: ") + e.what());
    return exit_failure;
  }
}

backend::Registry discover_plugins(const CommonOptions& options) {
  return backend::Registry::discover(backend::plugin_search_path(options.plugin_paths));
}

cases::Case load_case(const std::string& file, const CommonOptions& options, const backend::Registry& registry,
                      const std::optional<std::string>& backend) {
  cases::LoadOptions lo;
  for (const auto& o : options.overrides) lo.overrides.push_back(cases::parse_override(o));
  lo.backend_schemas = registry.config_schemas();
  lo.backend = backend;
  lo.refused_backends = registry.refusals();
  return cases::load_case(file, lo);
}

}  // namespace fish::cli
