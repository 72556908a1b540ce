#include "fishopt_lib.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "cli.hpp"
#include "fish/case/case.hpp"
#include "fish/fsi/files.hpp"
#include "fish/fsi/run.hpp"
#include "fish/opt/optimise.hpp"
#include "fish/opt/study.hpp"
#include "fish/post/plot.hpp"

namespace fish::apps {

namespace fs = std::filesystem;

namespace {

const char* const description =
    "fishopt: search case parameters (fin kinematics) with NLopt for speed, efficiency or cost of\n"
    "transport, under constraints, every evaluation a fishrun in this process.\n\n"
    "  fishopt STUDY -o DIR     run the study into DIR: journal.jsonl (every evaluation), best.yaml\n"
    "                           (a case fishrun runs as is), summary.json, convergence.png\n"
    "  fishopt --resume DIR     go on with DIR's study; journaled evaluations are not run again\n\n"
    "The study file: fishopt(1) and schemas/study.schema.json.\n"
    "SIGINT, SIGTERM or SIGHUP stops a study: the runs in flight stop at their next step and are\n"
    "dropped, the finished evaluations stay journaled, and summary.json and best.yaml are written of\n"
    "those.\n"
    "Exit status: 0 ok, 1 failure while running (or no feasible evaluation), 2 bad input or usage,\n"
    "128 + N stopped by signal N.";

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The study as the output folder keeps it: validated, defaults filled, the case file's path
// absolute, so that --resume needs nothing but the folder.
std::string study_for_folder(const opt::Study& s) {
  cases::Json doc = s.document;
  if (doc["case"].is_string()) {
    fs::path p = doc["case"].get<std::string>();
    if (p.is_relative()) p = fs::absolute(s.file.parent_path() / p).lexically_normal();
    doc["case"] = p.string();
  }
  return "# fishopt: the study as run (defaults filled in); fishopt --resume reads it\n" +
         cases::to_yaml(doc);
}

std::string table(const opt::Study& s, const opt::OptimiseResult& r) {
  std::string out = "| parameter | lower | upper | initial | best |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < s.parameters.size(); ++i) {
    const auto& p = s.parameters[i];
    out += "| " + p.name + " (" + p.key + ") | " + number(p.lower) + " | " + number(p.upper) + " | " +
           (r.initial ? number(r.initial->x[i]) : "-") + " | " + (r.best ? number(r.best->x[i]) : "-") + " |\n";
  }
  const auto value = [](const std::optional<opt::Evaluation>& e) {
    return e && e->objective ? number(*e->objective) + (e->feasible ? "" : " (infeasible)") : std::string("-");
  };
  out += "\n| | initial | best |\n|---|---|---|\n| " + s.objective.metric + " (" +
         (s.objective.maximise ? "maximise" : "minimise") + ") | " + value(r.initial) + " | " + value(r.best) + " |\n";
  for (std::size_t k = 0; k < s.constraints.size(); ++k) {
    const auto& c = s.constraints[k];
    std::string bound = (c.min ? number(*c.min) + " <= " : "") + c.metric + (c.max ? " <= " + number(*c.max) : "");
    const auto at = [&](const std::optional<opt::Evaluation>& e) {
      return e && e->constraints.size() > k ? number(e->constraints[k]) : std::string("-");
    };
    out += "| " + bound + " | " + at(r.initial) + " | " + at(r.best) + " |\n";
  }
  if (r.initial && r.best && r.initial->objective && *r.initial->objective != 0)
    out += "| gain | | " + number(100 * (*r.best->objective / *r.initial->objective - 1)) + " % |\n";
  out += "\n" + std::to_string(r.evaluations.size()) + " evaluations (" + std::to_string(r.new_evaluations) + " run now, " +
         std::to_string(r.failed) + " failed), " + r.algorithm + "\n";
  for (const auto& s2 : r.starts) out += "start " + std::to_string(s2.start) + ": " + s2.result + " after " + std::to_string(s2.evaluations) + " calls\n";
  if (!r.verified.empty()) {
    // Each verified point's objective and constraints on the study's backend and on the other.
    const std::string other = r.verified.front().verified.backend.value_or("?");
    const auto figure = [](const std::optional<double>& v) { return v ? number(*v) : std::string("-"); };
    out += "\n| evaluation | " + s.objective.metric + " | on " + other + " |";
    std::string rule = "|---|---|---|";
    for (const auto& c : s.constraints) out += " " + c.metric + " | on " + other + " |", rule += "---|---|";
    out += "\n" + rule + "\n";
    const opt::OptimiseResult::Verified* initial = nullptr;
    for (const auto& v : r.verified) {
      if (v.initial) initial = &v;
      out += "| " + std::to_string(v.study.id) + (v.initial ? " (initial)" : "") + " | " + figure(v.study.objective) +
             (v.study.feasible ? "" : " (infeasible)") + " | " +
             (v.verified.objective ? number(*v.verified.objective) + (v.verified.feasible ? "" : " (infeasible)")
                                   : "failed: " + v.verified.message) + " |";
      for (std::size_t k = 0; k < s.constraints.size(); ++k) {
        const auto at = [&](const opt::Evaluation& e) { return e.constraints.size() > k ? number(e.constraints[k]) : std::string("-"); };
        out += " " + at(v.study) + " | " + at(v.verified) + " |";
      }
      out += "\n";
    }
    // The best's gain over the initial point on both backends, where both have the figures.
    const auto& best = r.verified.front();
    const auto gain = [](const std::optional<double>& a, const std::optional<double>& b) {
      return a && b && *b != 0 ? number(100 * (*a / *b - 1)) + " %" : std::string("-");
    };
    if (initial && !best.initial)
      out += "gain of evaluation " + std::to_string(best.study.id) + " over the initial point: " +
             gain(best.study.objective, initial->study.objective) + ", on " + other + " " +
             gain(best.verified.objective, initial->verified.objective) + "\n";
  }
  return out;
}

}  // namespace

int fishopt_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  auto app = cli::make_app("fishopt", description);
  cli::CommonOptions common;
  std::string study_file, output_dir, resume_dir, verify_with;
  bool force = false;
  int threads = 0, verify_best = 3;
  app->add_option("STUDY", study_file, "The study file (YAML)")->type_name("");
  app->add_option("-o,--output", output_dir, "The folder to write (new or empty)")->type_name("DIR");
  app->add_option("--resume", resume_dir, "Go on with the study in DIR")->type_name("DIR");
  app->add_flag("--force", force, "Write into a folder that is not empty (its journal is started afresh)");
  app->add_option("--threads", threads, "Starts run at once (default: the study's threads)")->check(cli::positive());
  CLI::Option* verify = app->add_option("--verify-with", verify_with,
                                         "Re-run the best candidates and the initial point on this backend (e.g. ib) and report both")
                            ->type_name("BACKEND");
  app->add_option("--verify-best", verify_best, "How many of the best (distinct) candidates --verify-with re-runs")
      ->check(cli::positive())
      ->capture_default_str()
      ->needs(verify);  // alone it would be ignored
  cli::add_common_options(*app, common);
  if (int code = cli::parse(*app, args, out, err); code >= 0) return code;
  cli::Log log("fishopt", err, common.quiet);
  return cli::guarded(log, err, [&] {
    const bool resume = !resume_dir.empty();
    if (resume == !study_file.empty() || (!resume && output_dir.empty()) || (resume && (!output_dir.empty() || force))) {
      err << "fishopt: error: give STUDY -o DIR, or --resume DIR (alone)\n(see fishopt --help)\n";
      return cli::exit_usage;
    }
    const fs::path dir = resume ? fs::path(resume_dir) : fs::path(output_dir);
    bool reuse = false;  // --force into a folder that holds something
    if (resume) {
      if (!fs::exists(dir / "study.yaml"))
        throw cases::InputError({dir.string(), 0, 0}, "", "not a fishopt folder: it has no study.yaml");
      study_file = (dir / "study.yaml").string();
    } else if (fs::exists(dir) && (!fs::is_directory(dir) || !fs::is_empty(dir))) {
      if (!force || !fs::is_directory(dir))
        throw cases::InputError({dir.string(), 0, 0}, "", fs::is_directory(dir) ? "the output folder is not empty (--force to reuse it, --resume to go on)"
                                                                                : "exists and is not a folder");
      reuse = true;
    }
    const opt::Study study = opt::load_study(study_file, common.overrides);
    const backend::Registry registry = cli::discover_plugins(common);
    if (!verify_with.empty()) registry.get(verify_with);  // an unknown backend: say so before the search
    fs::create_directories(dir);
    // Held to the end: a second fishopt into this folder would interleave its journal with ours.
    std::optional<fsi::FolderLock> lock;
    try {
      lock.emplace(dir, fsi::FolderLock::study);
    } catch (const fsi::FolderError& e) {
      log.error(e.what());
      return cli::exit_usage;
    }
    if (reuse) fs::remove(dir / "journal.jsonl");
    if (!resume) fsi::write_file_atomically(dir / "study.yaml", study_for_folder(study));
    opt::OptimiseOptions o;
    o.output = dir;
    o.resume = resume;
    if (threads > 0) o.threads = threads;
    if (!verify_with.empty()) o.verify_with = verify_with, o.verify_best = verify_best;
    o.progress = [&](const std::string& line) { log.info(line); };
    o.warning = [&](const std::string& line) { log.warning(line); };
    o.interrupt = cli::received_signal;
    try {
      const opt::OptimiseResult r = [&] {
        cli::SignalGuard signals;
        return opt::optimise(study, registry, o);
      }();
      out << table(study, r);
      if (resume && r.new_evaluations == 0 && !r.interrupted &&
          r.verified.size() == static_cast<std::size_t>(r.verifications_journaled))  // nor a verification run
        log.warning("nothing to run: the study had ended, its " + std::to_string(r.journaled) +
                    " evaluations all journaled; the table and the files are written again from the journal");
      else
        log.info(std::to_string(r.new_evaluations) + " evaluations in " + number(r.wall_seconds) + " s: " +
                 number(r.evaluations_per_second) + " evaluations/s");
      if (r.interrupted) {
        log.info("stopped by signal " + std::to_string(r.interrupted) + " with " + std::to_string(r.evaluations.size()) +
                 " evaluations journaled (the figures above are theirs; an evaluation the signal stopped mid-run "
                 "was dropped): go on with fishopt --resume " + dir.string());
        return 128 + r.interrupted;
      }
      if (!r.best) {
        log.error("no feasible evaluation: see " + (dir / "journal.jsonl").string());
        return cli::exit_failure;
      }
      log.info("wrote " + (dir / "best.yaml").string() + ", summary.json, convergence.png");
      return cli::exit_ok;
    } catch (const post::Failure& e) {
      log.error(e.what());
      return cli::exit_failure;
    }
  });
}

}  // namespace fish::apps
