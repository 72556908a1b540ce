#include "fishrun_lib.hpp"

#include <cmath>
#include <iomanip>
#include <limits>

#include "cli.hpp"
#include "fish/case/run_files.hpp"
#include "fish/fsi/model.hpp"
#include "fish/fsi/run.hpp"
#include "fish/fsi/series.hpp"

namespace fish::apps {

namespace {

const char* const description =
    "fishrun: run a fishkit case (the multibody swimmer coupled to a hydrodynamic backend).\n\n"
    "  fishrun --check CASE          validate CASE and create its backend; print nothing on success\n"
    "  fishrun --list-backends       list the backend plugins found (name, version, description)\n"
    "  fishrun CASE -o DIR           run the simulation into the run folder DIR\n"
    "  fishrun --resume DIR          go on from the newest checkpoint in DIR\n\n"
    "The run folder gets case.resolved.yaml, meta.json, series.csv (one row per step; see\n"
    "fishrun(1) for the columns), surfaces/ and fields/ with .pvd series, and checkpoint/.\n"
    "SIGINT, SIGTERM or SIGHUP stops a run after a checkpoint; a resumed run (even after kill -9)\n"
    "writes series.csv and the frames byte for byte as an uninterrupted one.\n"
    "Exit status: 0 ok, 1 failure while running, 2 bad input or usage, 128 + N stopped by signal N.";

int list_backends(const cli::CommonOptions& common, const cli::Log& log, std::ostream& out) {
  const backend::Registry registry = cli::discover_plugins(common);
  for (const auto& r : registry.refused()) log.warning("refused plugin " + r.path.string() + ": " + r.reason);
  std::size_t width = 4;
  for (const auto& n : registry.names()) width = std::max(width, n.size());
  for (const auto& n : registry.names()) {
    const auto& api = registry.get(n).api();
    out << std::left << std::setw(static_cast<int>(width) + 2) << n << std::setw(10) << api.version
        << api.description << '\n';
  }
  return cli::exit_ok;
}

// Validates the case, creates its backend (so that its section is checked by the backend itself
// too) and gives it the initial motion (so that it refuses bodies it cannot take where they
// start), then destroys it.
int check(const std::string& file, const cli::CommonOptions& common, const std::optional<std::string>& backend,
          bool print_resolved, std::ostream& out, const cli::Log& log) {
  const backend::Registry registry = cli::discover_plugins(common);
  const cases::Case c = cli::load_case(file, common, registry, backend);
  for (const cases::Diagnostic& n : c.notices) log.warning(n.format());
  const backend::Plugin& plugin = registry.get(c.backend);
  const backend::ModelDescription description = fsi::model_description(c);
  std::optional<backend::Instance> instance;
  fsi::create_backend(instance, c, plugin, description);
  for (const std::string& w : instance->warnings()) log.warning(w);
  fsi::initial_loads(c, *instance, description);
  for (const std::string& w : instance->warnings()) log.warning(w);  // of the bodies where they start
  if (print_resolved) out << cases::resolved_yaml(c);
  return cli::exit_ok;
}

}  // namespace

int fishrun_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, bool terminal) {
  auto app = cli::make_app("fishrun", description);
  cli::CommonOptions common;
  std::string case_file, output_dir, resume_dir;
  std::string backend_name;
  bool check_only = false, list = false, print_resolved = false, force = false;
  long steps = -1;
  std::string until;  // a time, or "end" (time.end)
  app->add_option("CASE", case_file, "The case file (YAML)")->type_name("");
  app->add_option("-o,--output", output_dir, "The run folder to write")->type_name("DIR");
  app->add_flag("--check", check_only, "Validate CASE (and create its backend) and exit");
  app->add_flag("--print-resolved", print_resolved,
                "With --check: print the resolved case (includes, overrides, defaults) on stdout");
  app->add_flag("--list-backends", list, "List the backend plugins found and exit");
  app->add_option("--backend", backend_name, "Run the case on this backend instead of its own")->type_name("NAME");
  app->add_option("--steps", steps, "Stop after N time steps")->type_name("N")->check(cli::count());
  app->add_option("--until", until, "Stop at simulated time T (s), or with 'end' at time.end (a paused run "
                                    "resumed to its end)")
      ->type_name("T|end")
      ->check(cli::non_negative_or("end"));
  app->add_flag("--force", force, "Write into a non-empty run folder, an earlier run's outputs removed first");
  app->add_option("--resume", resume_dir, "Go on from the newest checkpoint of the run folder DIR (its own case)")
      ->type_name("DIR");
  cli::add_common_options(*app, common);
  if (int code = cli::parse(*app, args, out, err); code >= 0) return code;
  cli::Log log("fishrun", err, common.quiet);

  return cli::guarded(log, err, [&]() -> int {
    if (list) return list_backends(common, log, out);
    const bool resume = !resume_dir.empty();
    if (resume) {
      // The folder's own case, as it ran: nothing may change it.
      std::string clash = !case_file.empty() ? "a CASE" : !output_dir.empty() ? "-o" : !common.overrides.empty() ? "-s"
                        : !backend_name.empty() ? "--backend" : force ? "--force" : check_only || print_resolved ? "--check" : "";
      if (!clash.empty()) {
        log.error("--resume runs the case of its run folder as it started: " + clash + " cannot go with it");
        return cli::exit_usage;
      }
      case_file = (std::filesystem::path(resume_dir) / run_files::resolved_case).string();
      output_dir = resume_dir;
      if (!std::filesystem::exists(case_file)) {
        log.error("'" + resume_dir + "' is not a run folder (it has no case.resolved.yaml)");
        return cli::exit_usage;
      }
    }
    if (case_file.empty()) {
      log.error("no case file given (see fishrun --help)");
      return cli::exit_usage;
    }
    const std::optional<std::string> backend = backend_name.empty() ? std::nullopt : std::optional(backend_name);
    if (check_only || print_resolved) return check(case_file, common, backend, print_resolved, out, log);
    if (output_dir.empty()) {
      log.error("no run folder given: fishrun CASE -o DIR (or --check)");
      return cli::exit_usage;
    }
    const backend::Registry registry = cli::discover_plugins(common);
    const cases::Case c = cli::load_case(case_file, common, registry, backend);
    fsi::RunOptions options;
    options.output = output_dir;
    options.force = force;
    options.resume = resume;
    if (steps >= 0) options.steps = steps;
    if (!until.empty()) options.until = until == "end" ? std::numeric_limits<double>::infinity() : std::stod(until);
    options.meta = cli::build_info("fishrun", args);
    // On a terminal one line redrawn in place (\r, erase to the end), else a line every 5 s.
    bool drawn = false;
    auto end_line = [&] {
      if (drawn) err << '\n';
      drawn = false;
    };
    if (!common.quiet) {
      options.progress_interval = terminal ? 0.25 : 5.0;
      options.progress = [&](const std::string& line) {
        if (!terminal) return log.info(line);
        err << "\rfishrun: " << line << "\033[K" << std::flush;
        drawn = true;
      };
    }
    options.warning = [&](const std::string& line) {
      end_line();
      log.warning(line);
    };
    options.interrupt = cli::received_signal;
    fsi::RunSummary summary;
    try {
      cli::SignalGuard signals;
      summary = fsi::run(c, registry.get(c.backend), fsi::model_description(c), options);
    } catch (const fsi::FolderError& e) {
      end_line();
      log.error(e.what());
      return cli::exit_usage;
    } catch (const fsi::RunFailure& e) {
      end_line();
      log.error(e.what());
      return cli::exit_failure;
    } catch (const fsi::Interrupted& e) {
      end_line();
      log.info(e.what());
      return 128 + e.signal;
    } catch (...) {
      end_line();
      throw;
    }
    end_line();
    if (summary.resumed_from) log.info("resumed from the checkpoint of step " + std::to_string(*summary.resumed_from));
    if (c.coupling.scheme == "implicit")
      log.info("implicit coupling: " + fsi::format_number(std::round(summary.mean_iterations * 100) / 100) +
               " sub-iterations per step on average");
    log.info("done: " + std::to_string(summary.steps) + " steps to t = " + fsi::format_number(summary.time) +
             " s in " + fsi::format_number(std::round(summary.wall_seconds * 1000) / 1000) + " s; series in " +
             (std::filesystem::path(output_dir) / run_files::series).string());
    return cli::exit_ok;
  });
}

}  // namespace fish::apps
