#include "fish/post/plot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <fcntl.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "fish/case/diagnostic.hpp"
#include "fish/case/run_files.hpp"

extern char** environ;

namespace fish::post {

namespace fs = std::filesystem;

namespace {

// gnuplot single-quoted string: a quote is doubled.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : separator) + p;
  return out;
}

Panel panel_of(const std::string& what, const std::vector<Summary>& summaries, const std::vector<Series>& series,
               const std::vector<Signals>& signal, const PlotOptions& o) {
  Panel p;
  const bool several = summaries.size() > 1;
  const std::string fu = summaries.front().setup.dimension == 2 ? "N/m" : "N";
  const std::string pu = summaries.front().setup.dimension == 2 ? "W/m" : "W";
  const std::string direction = o.axis == Axis::heading ? "along the heading" : "x";
  p.xlabel = o.against_cycles ? "t / T (cycles)" : "t (s)";
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const Summary& s = summaries[i];
    const Signals& g = signal[i];
    const std::string prefix = several ? s.run + ": " : "";
    std::vector<double> x = g.t;
    if (o.against_cycles)
      for (double& v : x) v /= s.setup.period;
    const auto add = [&](const std::string& title, const std::vector<double>& y) {
      p.curves.push_back({prefix + title, x, y, false, true});
    };
    if (what == "speed") {
      p.ylabel = "U, " + direction + " (m/s)";
      add("U", g.speed);
    } else if (what == "forces") {
      p.ylabel = "F, " + direction + " (" + fu + ")";
      for (std::size_t b = 0; b < s.setup.bodies.size(); ++b) add(s.setup.bodies[b], g.body_force[b]);
      add("F_T (total)", g.total_force);
    } else if (what == "thrust") {
      p.xlabel = "cycle";
      p.ylabel = "cycle-mean F, " + direction + " (" + fu + ")";
      Curve total{prefix + "F_T", {}, {}, true, true}, propulsive{prefix + "F_P", {}, {}, true, true};
      for (const auto& c : s.cycles) {
        total.x.push_back(c.index + 1), total.y.push_back(c.total_force);
        propulsive.x.push_back(c.index + 1), propulsive.y.push_back(c.propulsive_force);
      }
      p.curves.push_back(total), p.curves.push_back(propulsive);
    } else if (what == "power") {
      p.ylabel = "P (" + pu + ")";
      if (!s.setup.actuated_joints.empty() || !s.setup.driven_reference()) add("P_c (joints)", g.joint_power);
      if (s.setup.driven_reference()) add("P_c (reference drive)", g.reference_power);
      add("P_out = F_P U", g.output_power);
    } else {  // a series column: plot() has refused any other name (check_plottable)
      p.ylabel = what + " (" + series[i].unit(what) + ")";
      add(what, series[i].column(what));
    }
  }
  return p;
}

// Runs gnuplot on script, its messages to log; a failure names `named` (the script a user edits
// and redraws).
void run_gnuplot(const fs::path& script, const fs::path& log, const fs::path& named) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::string program = "gnuplot", path = script.string();
  char* argv[] = {program.data(), path.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw Failure("cannot run gnuplot (" + std::string(std::strerror(spawned)) +
                  "): plots need gnuplot on the PATH (Debian: apt-get install gnuplot-nox)");
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    throw Failure("gnuplot failed on " + named.string() + ":\n" + text.str());
  }
}

}  // namespace

void check_plottable(const std::vector<std::string>& what, const std::vector<Series>& series) {
  for (const auto& w : what) {
    if (w == "speed" || w == "forces" || w == "thrust" || w == "power") continue;
    for (const auto& s : series)
      if (!s.has(w)) {
        const std::string guess = cases::closest_match(w, s.names);
        throw cases::InputError({"WHAT", 0, 0}, "",
                                "cannot plot '" + w + "': expected speed, forces, thrust, power or a column of " +
                                    s.file.string() + (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
      }
  }
}

fs::path default_plot_file(const fs::path& run, const std::vector<std::string>& what) {
  return run / run_files::post / ("plot-" + join(what, "+") + ".png");
}

void plot(const std::vector<Summary>& summaries, const std::vector<Series>& series, const PlotOptions& o,
          const fs::path& file) {
  check_plottable(o.what, series);
  std::vector<Signals> signal;  // each run's, once for all the panels
  for (std::size_t i = 0; i < summaries.size(); ++i) signal.push_back(signals(summaries[i].setup, series[i]));
  std::vector<Panel> panels;
  for (const auto& w : o.what) panels.push_back(panel_of(w, summaries, series, signal, o));
  std::vector<std::string> names;
  for (const auto& s : summaries) names.push_back(s.setup.name == s.run ? s.run : s.setup.name + " (" + s.run + ")");
  draw_panels(panels, join(names, " vs ") + ": " + join(o.what, ", "), file);
}

void draw_panels(const std::vector<Panel>& panels, const std::string& title, const fs::path& file) {
  if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
  fs::path stem = file;
  stem.replace_extension();
  const fs::path data = stem.string() + ".dat", script = stem.string() + ".gp", log = stem.string() + ".log";

  std::ofstream d(data);
  int block = 0;
  std::ostringstream gp;  // after its first lines, which name the terminal and the output
  gp << "set multiplot layout " << panels.size() << ",1 title " << quoted(title)
     << "\nset grid\nset key outside right top\nset lmargin 12\nset rmargin 28\n";
  for (const auto& p : panels) {
    gp << "set xlabel " << quoted(p.xlabel) << "\nset ylabel " << quoted(p.ylabel) << "\n";
    // Nothing to draw (every fishopt evaluation failed, say): an empty frame that says so, since
    // gnuplot refuses a plot command without a curve.
    const bool nothing = std::all_of(p.curves.begin(), p.curves.end(), [](const Curve& c) { return c.x.empty(); });
    if (nothing) gp << "set label 1 'no values to draw' at graph 0.5, 0.5 center\n";
    gp << "plot ";
    bool first = true;
    for (const Curve& curve : p.curves) {
      if (curve.x.empty()) continue;  // gnuplot refuses an empty block
      for (std::size_t i = 0; i < curve.x.size(); ++i) {
        char line[64];
        std::snprintf(line, sizeof line, "%.10g %.10g\n", curve.x[i], curve.y[i]);
        d << line;
      }
      d << "\n\n";
      gp << (first ? "" : ", ") << quoted(fs::absolute(data).string()) << " index " << block++ << " using 1:2 with "
         << (!curve.points ? "lines lw 2" : curve.line ? "linespoints lw 2 pt 7 ps 0.8" : "points pt 7 ps 0.6")
         << " title " << quoted(curve.title);
      first = false;
    }
    if (nothing) gp << "[0:1] [0:1] NaN notitle\nunset label 1";
    gp << "\n";
  }
  gp << "unset multiplot\n";
  d.close();
  if (!d) throw Failure("cannot write " + data.string());
  const auto head = [&](const fs::path& png) {
    return "# fishkit plot: edit and redraw with 'gnuplot " + script.filename().string() + "'\n" +
           "set terminal pngcairo size 1000," + std::to_string(80 + 360 * panels.size()) + " font 'DejaVu Sans,11' noenhanced\n" +
           "set output " + quoted(fs::absolute(png).string()) + "\n";
  };
  std::ofstream(script) << head(file) << gp.str();
  // Drawn by a copy of the script into a temporary, renamed when whole: a stopped fishpost leaves
  // no torn image.
  const fs::path drawing = script.string() + ".tmp", png = file.string() + ".tmp";
  std::ofstream(drawing) << head(png) << gp.str();
  try {
    run_gnuplot(drawing, log, script);
  } catch (...) {
    std::error_code ignored;
    fs::remove(drawing, ignored), fs::remove(png, ignored);
    throw;
  }
  fs::remove(drawing);
  fs::rename(png, file);
  fs::remove(log);
}

}  // namespace fish::post
