#include "bolter/launcher/metrics.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace bl = bolter::launcher;

// The step figures themselves are bolter::metrics' (common/metrics/test); here: which samples
// and which target the launcher hands it per joint and segment, and the table.
namespace {

std::filesystem::path temp_csv(const std::string& tag) {
  return std::filesystem::temp_directory_path() /
         ("rec-" + tag + "-" + std::to_string(::getpid()) + ".csv");
}

// A recording of 6 joints with t_s = 0.1 k; joint 1 follows q1, the others stay at 0 with
// setpoint 0; sp1 is the given setpoint column.
void write_recording(const std::filesystem::path& file, const std::vector<double>& q1,
                     const std::vector<double>& sp1) {
  std::ofstream out(file);
  out << "tick,t_s";
  for (int j = 1; j <= 6; ++j) out << ",q" << j << ",sp" << j;
  out << "\n";
  for (size_t k = 0; k < q1.size(); ++k) {
    out << k << "," << 0.1 * static_cast<double>(k) << "," << q1[k] << "," << sp1[k];
    for (int j = 2; j <= 6; ++j) out << ",0,0";
    out << "\n";
  }
}

void expect_step(const bl::JointSegment& joint, double start, double target, double overshoot_pct,
                 double settling_s) {
  EXPECT_DOUBLE_EQ(joint.start, start);
  EXPECT_DOUBLE_EQ(joint.target, target);
  ASSERT_TRUE(joint.step && joint.step->settling_time_2pct_s);
  EXPECT_NEAR(joint.step->overshoot_pct, overshoot_pct, 1e-9);
  EXPECT_NEAR(*joint.step->settling_time_2pct_s, settling_s, 1e-9);
}

}  // namespace

TEST(Metrics, EachSegmentIsAStepFromItsFirstSampleToTheFinalSetpoint) {
  // Two segments, [0, 0.4) and [0.4, end): up from 0 to 1 through a peak of 1.1, then down
  // from 1 to 0.5 through 0.4. Segment 1: overshoot 0.1 / 1 = 10 %; band |q - 1| <= 0.02, last
  // sample outside 1.1 at 0.2 s, the line to 1.0 at 0.3 s meets 1.02 at 0.28 s. Segment 2
  // (samples from 0.4 s): start 1.0, target 0.5, overshoot 0.1 / 0.5 = 20 %; band
  // |q - 0.5| <= 0.01: last sample outside 0.4 at 0.6 s, the line to 0.5 at 0.7 s meets 0.49 at
  // 0.69 s, 0.29 s after the segment's first sample. The setpoint column steps to 1 at 0.1 s
  // and to 0.5 at 0.5 s: the target is its value at the segment's end, not at its start.
  const auto file = temp_csv("segments");
  write_recording(file, {0.0, 0.2, 1.1, 1.0, 1.0, 0.6, 0.4, 0.5, 0.5},
                  {0.0, 1.0, 1.0, 1.0, 1.0, 0.5, 0.5, 0.5, 0.5});
  const auto segs = bl::segment_metrics(bl::read_recording(file), {0.0, 0.4}, {"up", "down"});
  std::filesystem::remove(file);
  ASSERT_EQ(segs.size(), 2u);
  expect_step(segs[0].joints[0], 0.0, 1.0, 10.0, 0.28);
  EXPECT_NEAR(segs[0].joints[0].step->steady_state_error, 0.0, 1e-12);  // last sample: 1.0
  expect_step(segs[1].joints[0], 1.0, 0.5, 20.0, 0.29);
  // Joints 2..6 stay at their setpoint: no step, no figures, "-" in the table.
  EXPECT_FALSE(segs[0].joints[1].step.has_value());
  const auto table = bl::format_metrics(segs);
  EXPECT_NE(table.find("10.00"), std::string::npos) << table;
  EXPECT_NE(table.find("0.280"), std::string::npos) << table;
}

TEST(Metrics, ASegmentEndingOutsideTheBandIsNotSettled) {
  // 0 -> 1 still at 1.2 in its last sample: outside the 2 % band, "not settled".
  const auto file = temp_csv("late");
  write_recording(file, {0.0, 0.5, 0.9, 1.2}, {1.0, 1.0, 1.0, 1.0});
  const auto segs = bl::segment_metrics(bl::read_recording(file), {0.0}, {"late"});
  std::filesystem::remove(file);
  ASSERT_TRUE(segs.at(0).joints[0].step);
  EXPECT_FALSE(segs[0].joints[0].step->settling_time_2pct_s.has_value());
  EXPECT_NE(bl::format_metrics(segs).find("not settled"), std::string::npos);
}

TEST(Metrics, RecordingRoundTripAndSegments) {
  const auto file = temp_csv("roundtrip");
  {
    std::ofstream out(file);
    out << "tick,t_s";
    for (int j = 1; j <= 6; ++j) out << ",q" << j << ",sp" << j;
    out << "\n";
    for (int k = 0; k < 4; ++k) {
      out << k << "," << 0.5 * k;
      for (int j = 1; j <= 6; ++j) out << "," << (k >= 2 ? 1.0 : 0.0) << "," << 1.0;
      out << "\n";
    }
  }
  const auto rec = bl::read_recording(file);
  EXPECT_EQ(rec.rows, 4u);
  const auto segs = bl::segment_metrics(rec, {0.0}, {"move"});
  ASSERT_EQ(segs.size(), 1u);
  ASSERT_TRUE(segs[0].joints[0].step.has_value());
  // Last sample outside the band: 0 at 0.5 s; the line to 1 at 1.0 s meets 0.98 at 0.99 s.
  EXPECT_NEAR(*segs[0].joints[0].step->settling_time_2pct_s, 0.99, 1e-12);
  EXPECT_FALSE(bl::format_metrics(segs).empty());
  std::ofstream(file) << "a,b\n1,x\n";
  EXPECT_THROW(bl::read_recording(file), std::runtime_error);
  std::filesystem::remove(file);
}
