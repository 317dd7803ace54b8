#pragma once
// Per-joint step metrics of a recorded run, and the recording's CSV reader.
//
// A recording is the plant emulator's per-tick CSV (services/plant_emulator/README.md):
// columns tick, t_s, then per joint j = 1..6: q<j> position (m), v<j> velocity (m/s),
// u<j> applied command, r<j> shaped reference, sp<j> planner setpoint, f<j> status flags.
//
// One motion segment [t0, t1) of joint j is a step from q at the segment's first sample to the
// setpoint at its end (what the planner finally asked for), measured by bolter::metrics
// (common/metrics/README.md: overshoot, 2 % settling time and steady-state error relative to
// that target, times from the segment's first sample). A joint whose target is within
// kMinStepM of its start does not move in that segment and gets no step figures (nor does any
// joint in a segment of fewer than 2 samples).
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bolter/metrics/step_metrics.hpp"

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

constexpr double kMinStepM = 1e-6;  // smaller moves are position noise, not a step

struct JointSegment {
  double start = 0.0;                        // q at the segment's first sample, m
  double target = 0.0;                       // the planner's setpoint at the segment's end, m
  std::optional<metrics::StepMetrics> step;  // empty: no step in the segment
};

struct SegmentMetrics {
  double t0 = 0.0;
  double t1 = 0.0;
  std::string label;
  std::array<JointSegment, 6> joints{};
};

// Segments the recording at the given times (each segment runs to the next time, the last to
// the end of the recording) and evaluates every joint against its setpoint column sp<j>.
std::vector<SegmentMetrics> segment_metrics(const Recording& rec, const std::vector<double>& starts,
                                            const std::vector<std::string>& labels);

// A fixed-width table, one row per joint per segment.
std::string format_metrics(const std::vector<SegmentMetrics>& segs);

// Writes a gnuplot script and runs gnuplot (pngcairo): one panel per joint with position,
// shaped reference and setpoint against time. Throws std::runtime_error if gnuplot fails.
void plot_recording(const std::filesystem::path& csv, const std::filesystem::path& png,
                    const std::string& title);

}  // namespace bolter::launcher
