#pragma once
// Per-joint step metrics of a recorded run, and the recording's CSV reader.
//
// A recording is the plant emulator's per-tick CSV (services/plant_emulator/README.md):
// columns tick, t_s, then per joint j = 1..6: q<j> position (m), v<j> velocity (m/s),
// u<j> applied command, r<j> shaped reference, sp<j> planner setpoint, f<j> status flags.
//
// For one motion segment [t0, t1) of joint j, with x0 = q(t0) and target = the setpoint at the
// end of the segment (what the planner finally asked for), step = target - x0:
//   overshoot      = max(0, max_t sign(step) (q(t) - target)) / |step|           (fraction)
//   settling time  = first time after which |q - target| stays <= band |step|, minus t0
//                    (band = 2 %); none when the last sample is outside the band
//   final error    = target - q(last sample before t1)
// Joints with |step| below min_step do not move in that segment: no overshoot/settling.
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace bolter::launcher {

struct Recording {
  std::map<std::string, std::vector<double>> columns;
  size_t rows = 0;
  const std::vector<double>& column(const std::string& name) const;  // throws if missing
  bool has(const std::string& name) const { return columns.count(name) != 0; }
};

// Reads a CSV with a header line; every cell must be a number. Throws std::runtime_error
// naming the file and line on malformed input.
Recording read_recording(const std::filesystem::path& file);

struct StepMetrics {
  bool moved = false;
  double start = 0.0;
  double target = 0.0;
  double overshoot = 0.0;                 // fraction of |step|
  std::optional<double> settling_time_s;  // none: not settled within the segment
  double final_error = 0.0;               // m
};

struct MetricsOptions {
  double band = 0.02;      // settling band, fraction of |step|
  double min_step = 1e-6;  // m
};

// Metrics of one signal q(t) against a target over the samples with t0 <= t < t1.
StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& q, double target,
                         double t0, double t1, const MetricsOptions& opt = {});

struct SegmentMetrics {
  double t0 = 0.0;
  double t1 = 0.0;
  std::string label;
  std::array<StepMetrics, 6> joints{};
};

// Segments the recording at the given times (each segment runs to the next time, the last to
// the end of the recording) and evaluates every joint against its setpoint column sp<j>.
std::vector<SegmentMetrics> segment_metrics(const Recording& rec, const std::vector<double>& starts,
                                            const std::vector<std::string>& labels,
                                            const MetricsOptions& opt = {});

// A fixed-width table, one row per joint per segment.
std::string format_metrics(const std::vector<SegmentMetrics>& segs);

// Writes a gnuplot script and runs gnuplot (pngcairo): one panel per joint with position,
// shaped reference and setpoint against time. Throws std::runtime_error if gnuplot fails.
void plot_recording(const std::filesystem::path& csv, const std::filesystem::path& png,
                    const std::string& title);

}  // namespace bolter::launcher
