#include "fishpost_lib.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli.hpp"
#include "fish/case/run_files.hpp"
#include "fish/fsi/files.hpp"
#include "fish/post/convergence.hpp"
#include "fish/post/plot.hpp"
#include "fish/post/run_folder.hpp"
#include "fish/post/summary.hpp"
#include "fish/post/vorticity.hpp"

namespace fish::apps {

namespace fs = std::filesystem;

namespace {

const char* const description =
    "fishpost: metrics, tables, plots and vorticity images from a run folder of fishrun.\n\n"
    "  fishpost RUN [RUN...] summary          cycle means, speed, power, efficiency (Markdown on\n"
    "                                         stdout; RUN/post/summary.json, summary.csv, cycles.csv)\n"
    "  fishpost RUN [RUN...] plot WHAT...     PNG plots of the series (RUN/post/plot-WHAT.png)\n"
    "  fishpost RUN vorticity                 images of the vorticity (or Q) from the field files\n"
    "                                         (RUN/post/vorticity/)\n"
    "  fishpost RUN RUN... convergence        the summary's figures under refinement: the order,\n"
    "                                         the value at h -> 0 and the GCI (Markdown on stdout)\n\n"
    "Several runs (or --compare RUN...) are put side by side (summary) or overlaid (plot).\n"
    "Definitions: fishpost(1) and cases.md (thesis Sec. 3.5.3).\n"
    "Exit status: 0 ok, 1 failure while running, 2 bad input or usage.";

struct Runs {
  std::vector<std::string> runs, compare;
  std::vector<std::string> all() const {
    std::vector<std::string> a = runs;
    a.insert(a.end(), compare.begin(), compare.end());
    return a;
  }
};

cases::Case load_run_case(const fs::path& run, const cli::CommonOptions& common, const backend::Registry& registry) {
  if (!fs::is_directory(run))
    throw cases::InputError({run.string(), 0, 0}, "", "not a folder (expected a run folder of fishrun)");
  const fs::path file = run / run_files::resolved_case;
  if (!fs::exists(file))
    throw cases::InputError({run.string(), 0, 0}, "", "not a run folder: it has no case.resolved.yaml");
  return cli::load_case(file.string(), common, registry);
}

// The run's name in tables and legends: the folder's own name.
std::string run_label(const fs::path& run) {
  const fs::path p = fs::path(run).lexically_normal();
  return (p.has_filename() ? p.filename() : p.parent_path().filename()).string();
}

post::SummaryOptions summary_options_from(const std::vector<std::string>& propulsors, const std::string& axis) {
  post::SummaryOptions o;
  if (!propulsors.empty()) o.propulsors = propulsors;
  o.axis = axis == "heading" ? post::Axis::heading : post::Axis::earth_x;
  return o;
}

// The number at a dotted key path of a run's resolved case (what the runs were refined in).
double refined_value(const cases::Case& c, const std::string& key, const fs::path& run) {
  std::string pointer;
  for (std::size_t start = 0; start <= key.size();) {
    const std::size_t dot = std::min(key.find('.', start), key.size());
    pointer += "/" + cases::pointer_token(key.substr(start, dot - start));
    start = dot + 1;
  }
  const cases::Json::json_pointer at(pointer);
  if (!c.document.root.contains(at) || !c.document.root.at(at).is_number())
    throw cases::InputError({(run / run_files::resolved_case).string(), 0, 0}, key, "a number (--by: the case value the runs were refined in)");
  return c.document.root.at(at).get<double>();
}

// A run whose backend limited its steps (a CFL limit) did not step at time.dt, so refined by
// time.dt its h is not its step: more steps than time.dt takes to the time reached (meta.json's
// steps and end_time; landing on a time.end that is not a whole number of dt takes that number
// rounded up, which adds none) say so.
std::string shorter_steps(const fs::path& run, double dt) {
  std::ifstream in(run / run_files::meta);
  const cases::Json meta = cases::Json::parse(in, nullptr, false);
  if (meta.is_discarded() || !meta.is_object() || !meta.contains("steps") || !meta["steps"].is_number() ||
      !meta.contains("end_time") || !meta["end_time"].is_number() || !(dt > 0))
    return {};
  const double steps = meta["steps"].get<double>(), end = meta["end_time"].get<double>();
  if (!(steps > std::ceil(end / dt - 1e-6))) return {};
  char text[256];
  std::snprintf(text, sizeof text, "its %.0f steps to t = %.6g s average %.4g s, less than time.dt = %.6g s (the backend limited them): time.dt is not its step", steps, end, end / steps, dt);
  return text;
}

}  // namespace

int fishpost_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  auto app = cli::make_app("fishpost", description);
  cli::CommonOptions common;
  Runs runs;
  app->add_option("RUN", runs.runs, "Run folders of fishrun")->type_name("")->required();
  app->require_subcommand(1);
  app->fallthrough();  // -q, -s and --plugin-path after the subcommand too
  cli::add_common_options(*app, common);

  // Options shared by summary and plot.
  std::vector<std::string> propulsors;
  std::string axis = "x";
  post::SummaryOptions so;
  double period = 0, length = 0, amplitude = 0, force_tol = 0, speed_tol = 0;
  int last_cycles = 0;
  const auto add_metric_options = [&](CLI::App& sub) {
    sub.add_option("--compare", runs.compare, "More run folders, side by side with RUN")->type_name("RUN...");
    sub.add_option("--propulsors", propulsors, "Bodies whose force is F_P (default: the case's post.propulsors, "
                                               "else every body but the reference body)")
        ->delimiter(',')
        ->type_name("B,B...");
    sub.add_option("--axis", axis, "Swimming direction: x (earth X, the thesis's x components) or heading (the "
                                   "reference body's x axis)")
        ->check(CLI::IsMember({"x", "heading"}))
        ->capture_default_str();
    sub.add_option("--period", period, "Cycle length, s (default: the case's time.period)")->check(cli::positive());
    sub.add_option("--length", length, "Body length, m (default: post.length, else the swimmer's extent at t = 0)")
        ->check(cli::positive());
    sub.add_option("--amplitude", amplitude, "Peak-to-peak tail excursion for St, m (default: post.amplitude)")
        ->check(cli::positive());
    sub.add_option("--force-tolerance", force_tol, "Quasi-steady: |cycle-mean F_T| <= this x cycle RMS of F_P "
                                                   "(default: post.force_tolerance, else 0.05)")
        ->check(cli::positive());
    sub.add_option("--speed-tolerance", speed_tol, "Quasi-steady: cycle-mean speed changes by <= this x itself "
                                                   "(default: post.speed_tolerance, else 0.01)")
        ->check(cli::positive());
    sub.add_option("--cycles", last_cycles, "Average over the last N complete cycles instead of the quasi-steady ones")
        ->check(cli::positive());
  };

  CLI::App* summary = app->add_subcommand("summary", "Cycle means and the swimming figures of each run");
  add_metric_options(*summary);
  bool csv = false;
  summary->add_flag("--csv", csv, "CSV on stdout instead of the Markdown table");

  CLI::App* plot = app->add_subcommand("plot", "PNG plots of series columns, several runs overlaid");
  add_metric_options(*plot);
  post::PlotOptions po;
  plot->add_option("WHAT", po.what, "speed, forces, thrust (cycle-mean F_T), power, or series column names")
      ->required()
      ->type_name("");
  std::string against = "time";
  plot->add_option("--against", against, "Horizontal axis: time (s) or cycles (t / period)")
      ->check(CLI::IsMember({"time", "cycles"}))
      ->capture_default_str();
  std::string plot_output;
  plot->add_option("-o,--output", plot_output, "The PNG file (default RUN/post/plot-WHAT.png)")->type_name("FILE");

  CLI::App* convergence = app->add_subcommand("convergence", "The summary's figures under refinement (grid or time step)");
  add_metric_options(*convergence);
  std::string by;
  double assumed_order = 1;
  convergence->add_option("--by", by, "The case value the runs differ in, a key path (default: backends.<backend>.cell_size)")
      ->type_name("KEY");
  convergence->add_option("--order", assumed_order, "The order assumed with two runs (three or more: observed)")
      ->check(cli::positive())
      ->capture_default_str();
  convergence->add_flag("--csv", csv, "CSV on stdout instead of the Markdown table");

  CLI::App* vorticity = app->add_subcommand("vorticity", "Vorticity or Q-criterion images from the field files");
  post::VorticityOptions vo;
  std::string range, plane;
  vorticity->add_option("--quantity", vo.quantity, "vorticity or q (Q-criterion, 3D)")
      ->check(CLI::IsMember({"vorticity", "q"}))
      ->capture_default_str();
  vorticity->add_option("--component", vo.component, "3D vorticity component: x, y, z (default: normal to the plane)")
      ->check(CLI::IsMember({"x", "y", "z"}));
  vorticity->add_option("--plane", plane, "3D: the axis-aligned slice, e.g. z=0 (default: the middle of the z range)")
      ->type_name("AXIS=VALUE");
  vorticity->add_option("--project", vo.project, "3D: maximum-intensity projection along this axis instead of a slice")
      ->check(CLI::IsMember({"x", "y", "z"}));
  vorticity->add_option("--range", range, "Colour range LO,HI, symmetric about 0 by default (default: the "
                                          "largest |value| over the frames drawn)")
      ->type_name("LO,HI");
  vorticity->add_option("--every", vo.every, "Every Nth frame of fields.pvd")->check(cli::positive())->capture_default_str();
  vorticity->add_option("--width", vo.width, "Image width of the field, pixels")->check(CLI::Range(64, 8192))->capture_default_str();
  vorticity->add_flag("--gif", vo.gif, "Also an animated GIF of the frames (post/vorticity/vorticity.gif)");

  if (int code = cli::parse(*app, args, out, err); code >= 0) return code;
  cli::Log log("fishpost", err, common.quiet);
  return cli::guarded(log, err, [&] {
    const backend::Registry registry = cli::discover_plugins(common);
    so = summary_options_from(propulsors, axis);
    if (period > 0) so.period = period;
    if (length > 0) so.length = length;
    if (amplitude > 0) so.amplitude = amplitude;
    if (force_tol > 0) so.force_tolerance = force_tol;
    if (speed_tol > 0) so.speed_tolerance = speed_tol;
    if (last_cycles > 0) so.last_cycles = last_cycles;

    // Every run's summary (plot needs it too, for cycles and the propulsive force).
    std::vector<post::Summary> summaries;
    std::vector<post::Series> series;
    std::vector<cases::Case> run_cases;
    // The runs' cases and series are read, and the plot's names checked, before any run's
    // warnings are told: a refused command line prints its refusal alone.
    const auto summarise_all = [&] {
      for (const auto& r : runs.all()) {
        run_cases.push_back(load_run_case(r, common, registry));
        series.push_back(post::read_series(fs::path(r) / run_files::series));
      }
      if (*plot) post::check_plottable(po.what, series);
      for (std::size_t i = 0; i < run_cases.size(); ++i) {
        const std::string r = runs.all()[i];
        const cases::Case& c = run_cases[i];
        if (series[i].incomplete_last_row) log.warning(r + ": series.csv ends in an incomplete row (a run in progress?): left out");
        summaries.push_back(post::summarise(post::summary_setup(c, so), series[i], post::read_power_frames(r)));
        summaries.back().run = run_label(r);
        if (series[i].rows() > 0)
          if (const auto w = post::unfinished_run_warning(r, series[i].time().back(), c.time.end))
            summaries.back().warnings.insert(summaries.back().warnings.begin(), *w);
        for (const auto& w : post::read_run_warnings(r)) summaries.back().warnings.push_back("the run warned: " + w);
        for (const auto& w : summaries.back().warnings) log.warning(r + ": " + w);
      }
    };

    if (*summary) {
      summarise_all();
      for (std::size_t i = 0; i < summaries.size(); ++i) {
        const fs::path dir = fs::path(runs.all()[i]) / run_files::post;
        fs::create_directories(dir);
        fsi::write_file_atomically(dir / "summary.json", post::to_json(summaries[i]).dump(2) + "\n");
        fsi::write_file_atomically(dir / "summary.csv", post::summary_csv({summaries[i]}));
        fsi::write_file_atomically(dir / "cycles.csv", post::cycles_csv(summaries[i]));
        log.info("wrote " + (dir / "summary.json").string() + ", summary.csv, cycles.csv");
      }
      out << (csv ? post::summary_csv(summaries) : post::markdown(summaries));
      return cli::exit_ok;
    }
    if (*convergence) {
      if (runs.all().size() < 2) throw cases::InputError({"RUN", 0, 0}, "", "two runs or more of one case, at different resolutions");
      for (std::size_t i = 0; i < runs.all().size(); ++i)
        for (std::size_t j = 0; j < i; ++j) {
          std::error_code ec;
          if (fs::equivalent(runs.all()[i], runs.all()[j], ec))
            throw cases::InputError({"RUN", 0, 0}, "", "different run folders (" + runs.all()[j] + " and " + runs.all()[i] + " are one folder)");
        }
      summarise_all();
      std::vector<double> h;
      std::vector<std::string> labels;
      std::string key = by;
      for (std::size_t i = 0; i < runs.all().size(); ++i) {
        const std::string r = runs.all()[i];
        const cases::Case& c = run_cases[i];
        if (key.empty()) {
          if (!c.backend_config.contains("cell_size"))
            throw cases::InputError({"--by", 0, 0}, "", "a key path: backend '" + c.backend + "' has no cell_size (e.g. --by time.dt)");
          key = "backends." + c.backend + ".cell_size";
        }
        if (c.name != summaries.front().setup.name)
          throw cases::InputError({(fs::path(r) / run_files::resolved_case).string(), 0, 0}, "name",
                                  "the case of the first run, '" + summaries.front().setup.name + "' (got '" + c.name + "')");
        h.push_back(refined_value(c, key, r));
        labels.push_back(run_label(r));
        if (i > 0)
          if (const auto other = post::other_differences(run_cases.front().document.root, c.document.root, key); !other.empty()) {
            std::string keys;
            for (std::size_t k = 0; k < other.size() && k < 8; ++k) keys += (k ? ", " : "") + other[k];
            if (other.size() > 8) keys += " and " + std::to_string(other.size() - 8) + " more";
            log.warning(r + ": its case differs from " + runs.all().front() + "'s in more than " + key + ": " + keys +
                        " (the figures then compare different problems, not one refined)");
          }
        if (key == "time.dt")
          if (const std::string shorter = shorter_steps(r, h.back()); !shorter.empty()) log.warning(r + ": " + shorter);
      }
      for (std::size_t i = 0; i < h.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
          if (h[i] == h[j]) throw cases::InputError({"RUN", 0, 0}, key, "a different value in each run (" + labels[j] + " and " + labels[i] + " share it)");
      // Figures are comparable only over the same cycles.
      const auto window = [](const post::Summary& s) {
        return s.partial ? std::string("the whole run (shorter than a period)") : "cycles " + std::to_string(s.window_first + 1) + "-" + std::to_string(s.window_last + 1);
      };
      for (const auto& s : summaries)
        if (window(s) != window(summaries.front()))
          throw cases::InputError({"RUN", 0, 0}, "", "the same cycles averaged in every run (" + labels.front() + ": " + window(summaries.front()) + ", " +
                                                         s.run + ": " + window(s) + "): run each to the same number of complete cycles");
      const auto figures = post::summary_convergence(summaries, h, assumed_order);
      out << (csv ? post::convergence_csv(figures) : post::convergence_markdown(figures, labels, key));
      return cli::exit_ok;
    }
    if (*plot) {
      summarise_all();
      po.against_cycles = against == "cycles";
      po.axis = so.axis;
      const fs::path file = plot_output.empty() ? post::default_plot_file(runs.all().front(), po.what) : fs::path(plot_output);
      post::plot(summaries, series, po, file);
      log.info("wrote " + file.string());
      return cli::exit_ok;
    }
    // vorticity
    if (runs.all().size() != 1) throw cases::InputError({"RUN", 0, 0}, "", "vorticity draws one run at a time");
    if (!range.empty()) vo.range = post::parse_range(range);
    if (!plane.empty()) vo.plane = post::parse_plane(plane);
    const fs::path run = runs.all().front();
    const cases::Case c = load_run_case(run, common, registry);
    const post::VorticityResult r = post::render_vorticity(run, c.time.period, vo, [&](const std::string& m) { log.info(m); });
    if (r.all_zero) log.warning(run.string() + ": the frames drawn are zero everywhere (a still start?): the colour range is -1 to 1");
    char range_text[96];
    std::snprintf(range_text, sizeof range_text, " (range %.6g to %.6g)", r.range[0], r.range[1]);
    log.info("wrote " + std::to_string(r.images.size()) + (r.images.size() == 1 ? " image" : " images") + " to " +
             (run / run_files::post / "vorticity").string() + range_text);
    return cli::exit_ok;
  });
}

}  // namespace fish::apps
