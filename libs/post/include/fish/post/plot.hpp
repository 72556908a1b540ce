// PNG plots of a run's series with gnuplot (driven as a subprocess): the data and the script are
// kept beside the image (plot-WHAT.dat, plot-WHAT.gp) so a plot can be restyled and redrawn.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "fish/post/summary.hpp"

namespace fish::post {

// A failure while producing an output (not bad input): gnuplot missing or failing, a file that
// cannot be written.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Curves and panels for draw_panels: lines, or points joined by lines.
struct Curve {
  std::string title;
  std::vector<double> x, y;
  bool points = false;  // mark each point
  bool line = true;     // join them
};

struct Panel {
  std::string xlabel, ylabel;
  std::vector<Curve> curves;
};

// One PNG of the panels stacked, with a title; file.dat and file.gp beside it. Throws Failure.
void draw_panels(const std::vector<Panel>& panels, const std::string& title, const std::filesystem::path& file);

struct PlotOptions {
  // One panel each: speed, forces, thrust (cycle-mean F_T and F_P), power, or a series column.
  std::vector<std::string> what;
  bool against_cycles = false;  // t / period on the horizontal axis
  Axis axis = Axis::earth_x;
};

// Throws cases::InputError naming the first item of what that is neither a named plot nor a
// column of every series (with the nearest column name).
void check_plottable(const std::vector<std::string>& what, const std::vector<Series>& series);

std::filesystem::path default_plot_file(const std::filesystem::path& run, const std::vector<std::string>& what);

// Draws every run (summaries[i] with series[i]) overlaid, one panel per item of options.what.
// Throws cases::InputError for an unknown item, Failure when gnuplot fails.
void plot(const std::vector<Summary>& summaries, const std::vector<Series>& series, const PlotOptions& options,
          const std::filesystem::path& file);

}  // namespace fish::post
