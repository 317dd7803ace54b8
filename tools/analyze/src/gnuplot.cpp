#include "gnuplot.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace bolter::analyze {
namespace {

// gnuplot strings in double quotes: escape backslash and double quote.
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string gnuplot_script(const Plot& plot, const std::string& png_path) {
  std::ostringstream s;
  s.precision(12);
  s << "set terminal pngcairo size " << plot.width << "," << plot.height
    << " enhanced font 'DejaVu Sans,11'\n";
  s << "set output " << quote(png_path) << "\n";
  s << "set title " << quote(plot.title) << " noenhanced\n";
  s << "set xlabel " << quote(plot.xlabel) << " noenhanced\n";
  s << "set ylabel " << quote(plot.ylabel) << " noenhanced\n";
  s << "set grid\nset key inside right top box opaque noenhanced\n";
  if (plot.logx) s << "set logscale x\n";
  if (plot.logy) s << "set logscale y\n";
  if (plot.yrange) s << "set yrange [" << plot.yrange->first << ":" << plot.yrange->second << "]\n";
  if (plot.xrange) s << "set xrange [" << plot.xrange->first << ":" << plot.xrange->second << "]\n";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& ser = plot.series[i];
    s << "$D" << i << " << EOD\n";
    for (std::size_t k = 0; k < ser.x.size() && k < ser.y.size(); ++k) {
      if (std::isfinite(ser.x[k]) && std::isfinite(ser.y[k])) {
        s << ser.x[k] << " " << ser.y[k] << "\n";
      } else {
        s << "\n";  // a gap in the line
      }
    }
    s << "EOD\n";
  }
  s << "plot ";
  bool first = true;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& ser = plot.series[i];
    s << (first ? "" : ", \\\n     ") << "$D" << i << " using 1:2 with " << ser.style << " "
      << ser.extra << " title " << quote(ser.label);
    first = false;
  }
  for (const double h : plot.hlines) {
    s << (first ? "" : ", \\\n     ") << h
      << " with lines linecolor rgb '#999999' dashtype 3 notitle";
    first = false;
  }
  s << "\nunset output\n";
  return s.str();
}

void render_png(const Plot& plot, const std::string& png_path) {
  if (plot.series.empty()) throw std::runtime_error("plot " + png_path + ": no data series");
  const auto parent = std::filesystem::path(png_path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent)) {
    throw std::runtime_error("plot " + png_path + ": directory " + parent.string() +
                             " does not exist");
  }
  const std::string script = gnuplot_script(plot, png_path);
  // gnuplot's own messages go to our stderr, never stdout (stdout carries the JSON object).
  FILE* pipe = popen("gnuplot 1>&2", "w");
  if (pipe == nullptr) throw std::runtime_error("plot " + png_path + ": cannot start gnuplot");
  const std::size_t written = std::fwrite(script.data(), 1, script.size(), pipe);
  const int status = pclose(pipe);
  if (written != script.size() || status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("plot " + png_path + ": gnuplot failed (is gnuplot-nox installed?)");
  }
  if (!std::filesystem::is_regular_file(png_path) || std::filesystem::file_size(png_path) == 0) {
    throw std::runtime_error("plot " + png_path + ": gnuplot wrote no image");
  }
}

}  // namespace bolter::analyze
