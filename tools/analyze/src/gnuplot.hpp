#pragma once
// A small gnuplot driver: PNG (pngcairo) line plots with axis labels, units, legend and title.
// The data travel inside the script as datablocks, so nothing but the PNG is written.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bolter::analyze {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";  // gnuplot "with" clause, e.g. "lines", "linespoints", "points"
  std::string extra;            // e.g. "dashtype 2" or "linewidth 2"
};

struct Plot {
  std::string title;
  std::string xlabel;  // with unit, e.g. "time t (s)"
  std::string ylabel;
  std::vector<PlotSeries> series;
  bool logx = false;
  bool logy = false;
  std::optional<std::pair<double, double>> yrange;  // clip (e.g. for a diverging response)
  std::optional<std::pair<double, double>> xrange;
  std::vector<double> hlines;  // horizontal reference lines (drawn thin, grey)
  int width = 1000;
  int height = 600;
};

// Renders `plot` to `png_path`; throws std::runtime_error if gnuplot fails or is missing.
void render_png(const Plot& plot, const std::string& png_path);

// The gnuplot script render_png would run (for tests and debugging).
std::string gnuplot_script(const Plot& plot, const std::string& png_path);

}  // namespace bolter::analyze
