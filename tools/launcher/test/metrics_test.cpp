#include "bolter/launcher/metrics.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

namespace bl = bolter::launcher;

namespace {
constexpr double kDt = 0.001;
constexpr double kZeta = 0.3;
constexpr double kOmega = 40.0;  // rad/s

// Standard second-order step response from 0 to 1.
double second_order_step(double t) {
  const double wd = kOmega * std::sqrt(1 - kZeta * kZeta);
  const double phi = std::acos(kZeta);
  return 1.0 -
         std::exp(-kZeta * kOmega * t) * std::sin(wd * t + phi) / std::sqrt(1 - kZeta * kZeta);
}
}  // namespace

TEST(Metrics, SecondOrderStepMatchesTheClosedFormOvershoot) {
  std::vector<double> t, q;
  for (int k = 0; k < 2000; ++k) {
    t.push_back(k * kDt);
    q.push_back(second_order_step(k * kDt));
  }
  const auto m = bl::step_metrics(t, q, 1.0, 0.0, 10.0);
  // Peak overshoot of a second-order system: exp(-zeta pi / sqrt(1 - zeta^2)) = 0.3723 for 0.3.
  const double expected = std::exp(-kZeta * M_PI / std::sqrt(1 - kZeta * kZeta));
  EXPECT_TRUE(m.moved);
  EXPECT_NEAR(m.overshoot, expected, 1e-3);  // sampled peak, 1 ms grid
  ASSERT_TRUE(m.settling_time_s.has_value());
  // The 2 % envelope exp(-zeta w t)/sqrt(1-zeta^2) = 0.02 is reached at t = 0.331 s; the last
  // band exit is at or before the envelope time.
  const double envelope = -std::log(0.02 * std::sqrt(1 - kZeta * kZeta)) / (kZeta * kOmega);
  EXPECT_LE(*m.settling_time_s, envelope + kDt);
  EXPECT_GT(*m.settling_time_s, 0.5 * envelope);
  EXPECT_NEAR(m.final_error, 0.0, 1e-9);
}

TEST(Metrics, DownwardStepsAndStillJoints) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3};
  // 1 -> 0 with an undershoot to -0.1: 10 % overshoot in the motion's direction.
  const auto down = bl::step_metrics(t, {1.0, 0.2, -0.1, 0.0}, 0.0, 0.0, 1.0);
  EXPECT_NEAR(down.overshoot, 0.1, 1e-12);
  ASSERT_TRUE(down.settling_time_s.has_value());
  EXPECT_NEAR(*down.settling_time_s, 0.3, 1e-12);
  const auto still = bl::step_metrics(t, {0.5, 0.5, 0.5, 0.5}, 0.5, 0.0, 1.0);
  EXPECT_FALSE(still.moved);
  // Last sample outside the band: not settled.
  const auto late = bl::step_metrics(t, {0.0, 0.5, 0.9, 1.2}, 1.0, 0.0, 1.0);
  EXPECT_FALSE(late.settling_time_s.has_value());
}

TEST(Metrics, RecordingRoundTripAndSegments) {
  const auto file =
      std::filesystem::temp_directory_path() / ("rec-" + std::to_string(::getpid()) + ".csv");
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
  EXPECT_TRUE(segs[0].joints[0].moved);
  EXPECT_NEAR(*segs[0].joints[0].settling_time_s, 1.0, 1e-12);  // inside the band from t = 1.0
  EXPECT_FALSE(bl::format_metrics(segs).empty());
  std::ofstream(file) << "a,b\n1,x\n";
  EXPECT_THROW(bl::read_recording(file), std::runtime_error);
  std::filesystem::remove(file);
}
