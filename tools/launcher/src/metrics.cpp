#include "bolter/launcher/metrics.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <span>
#include <sstream>
#include <stdexcept>

namespace bolter::launcher {

const std::vector<double>& Recording::column(const std::string& name) const {
  const auto it = columns.find(name);
  if (it == columns.end()) throw std::runtime_error("recording has no column '" + name + "'");
  return it->second;
}

Recording read_recording(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the recording", file.string()));
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(fmt::format("{}: empty recording", file.string()));
  std::vector<std::string> names;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) names.push_back(c);
  }
  Recording rec;
  std::vector<std::vector<double>*> cols;
  for (const auto& n : names) {
    // Two cells into one column would make it longer than the others.
    if (rec.columns.count(n))
      throw std::runtime_error(
          fmt::format("{}:1: column '{}' appears twice in the header", file.string(), n));
    cols.push_back(&rec.columns[n]);
  }
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::stringstream ss(line);
    size_t i = 0;
    for (std::string c; std::getline(ss, c, ','); ++i) {
      if (i >= cols.size())
        throw std::runtime_error(
            fmt::format("{}:{}: more cells than header columns", file.string(), line_no));
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end == c.c_str() || *end != '\0')
        throw std::runtime_error(
            fmt::format("{}:{}: '{}' is not a number", file.string(), line_no, c));
      cols[i]->push_back(v);
    }
    if (i != cols.size())
      throw std::runtime_error(
          fmt::format("{}:{}: {} cells, header has {}", file.string(), line_no, i, cols.size()));
    ++rec.rows;
  }
  return rec;
}

std::vector<SegmentMetrics> segment_metrics(const Recording& rec, const std::vector<double>& starts,
                                            const std::vector<std::string>& labels) {
  const auto& t = rec.column("t_s");
  std::vector<SegmentMetrics> out;
  for (size_t s = 0; s < starts.size(); ++s) {
    SegmentMetrics seg;
    seg.t0 = starts[s];
    seg.t1 = s + 1 < starts.size() ? starts[s + 1] : (t.empty() ? seg.t0 : t.back() + 1.0);
    seg.label = s < labels.size() ? labels[s] : "";
    // The samples of the segment: [first, last].
    size_t first = t.size();
    size_t last = t.size();
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] < seg.t0 || t[i] >= seg.t1) continue;
      if (first == t.size()) first = i;
      last = i;
    }
    if (first == t.size()) {
      out.push_back(seg);
      continue;
    }
    const auto n = last - first + 1;
    const std::span<const double> ts(t.data() + first, n);
    for (int j = 0; j < 6; ++j) {
      const auto& q = rec.column(fmt::format("q{}", j + 1));
      const auto& sp = rec.column(fmt::format("sp{}", j + 1));
      auto& joint = seg.joints[static_cast<size_t>(j)];
      joint.start = q[first];
      // The setpoint the planner holds at the end of the segment is the target.
      joint.target = std::isfinite(sp[last]) ? sp[last] : q[last];
      if (std::abs(joint.target - joint.start) < kMinStepM || n < 2) continue;
      try {
        joint.step = metrics::step_metrics(ts, std::span<const double>(q.data() + first, n),
                                           {.target = joint.target, .start = joint.start});
      } catch (const std::invalid_argument& e) {
        // A recording is data from a file: a series the metrics refuse is bad input, named.
        throw std::runtime_error(
            fmt::format("recording, segment from t = {} s, joint {}: {}", seg.t0, j + 1, e.what()));
      }
    }
    out.push_back(seg);
  }
  return out;
}

std::string format_metrics(const std::vector<SegmentMetrics>& segs) {
  std::string s =
      fmt::format("{:>8} {:<28} {:>5} {:>10} {:>10} {:>11} {:>12} {:>13}\n", "t s", "goal", "joint",
                  "start m", "target m", "overshoot %", "settling s", "final err m");
  for (const auto& seg : segs) {
    const auto label = seg.label.substr(0, 28);
    for (int j = 0; j < 6; ++j) {
      const auto& joint = seg.joints[static_cast<size_t>(j)];
      const auto& m = joint.step;
      const auto over = m ? fmt::format("{:.2f}", m->overshoot_pct) : std::string("-");
      const auto settle = !m ? std::string("-")
                          : m->settling_time_2pct_s
                              ? fmt::format("{:.3f}", *m->settling_time_2pct_s)
                              : std::string("not settled");
      const auto error = m ? fmt::format("{:.3e}", m->steady_state_error) : std::string("-");
      s += fmt::format("{:>8.3f} {:<28} {:>5} {:>10.4f} {:>10.4f} {:>11} {:>12} {:>13}\n", seg.t0,
                       label, j + 1, joint.start, joint.target, over, settle, error);
    }
  }
  return s;
}

void plot_recording(const std::filesystem::path& csv, const std::filesystem::path& png,
                    const std::string& title) {
  const auto script = png.string() + ".gp";
  {
    std::ofstream gp(script);
    gp << "set terminal pngcairo size 1400,1050 font 'sans,10'\n";
    gp << "set output '" << png.string() << "'\n";
    gp << "set datafile separator ','\n";
    gp << "set key autotitle columnhead\n";
    gp << "set multiplot layout 3,2 title '" << title << "'\n";
    for (int j = 1; j <= 6; ++j) {
      gp << "set title 'joint " << j << "'\nset xlabel 't (s)'\nset ylabel 'm'\nset grid\n";
      gp << "plot '" << csv.string() << "' using 't_s':'q" << j
         << "' with lines lw 2 title 'position', '' using 't_s':'r" << j
         << "' with lines dt 2 title 'shaped ref', '' using 't_s':'sp" << j
         << "' with lines dt 3 title 'setpoint'\n";
    }
    gp << "unset multiplot\n";
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) ::dup2(devnull, STDOUT_FILENO);
    ::execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::filesystem::remove(script);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format("gnuplot failed ({}) writing {}",
                                         WIFEXITED(status) && WEXITSTATUS(status) == 127
                                             ? "is gnuplot installed?"
                                             : "status " + std::to_string(status),
                                         png.string()));
}

}  // namespace bolter::launcher
