#include "bolter/plant_emulator/engine.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "bolter/plant/hydraulic_params.hpp"

namespace pe = bolter::plant_emulator;
namespace pl = bolter::plant;

namespace {
constexpr double kTs = 1e-3;
constexpr int kTimeout = 3;

std::array<pe::JointModel, pe::kJointCount> linear_joints(double x0) {
  const auto p = pl::paper_plant();
  return {pe::JointModel::linear(p, kTs, x0), pe::JointModel::linear(p, kTs, x0),
          pe::JointModel::linear(p, kTs, x0), pe::JointModel::linear(p, kTs, x0),
          pe::JointModel::linear(p, kTs, x0), pe::JointModel::linear(p, kTs, x0)};
}

std::array<std::optional<pe::ValveInput>, pe::kJointCount> all(std::uint64_t k, double u) {
  std::array<std::optional<pe::ValveInput>, pe::kJointCount> f;
  for (auto& x : f) x = pe::ValveInput{k, u, false};
  return f;
}
}  // namespace

TEST(Engine, LinearJointsFollowTheExactZeroOrderHoldPlantBitForBit) {
  pe::Engine e(linear_joints(0.3), kTimeout, kTs);
  pl::DiscreteLinearPlant ref(pl::paper_plant(), kTs);
  ref.reset(0.3);
  for (std::uint64_t k = 0; k < 50; ++k) {
    const double u = 0.01 * std::sin(0.1 * static_cast<double>(k));
    e.advance(all(k, u));
    ref.step(u);
    ASSERT_EQ(e.readings()[2].position, ref.position()) << k;  // same arithmetic, same bits
    ASSERT_EQ(e.readings()[2].velocity, ref.velocity()) << k;
  }
  EXPECT_EQ(e.tick(), 50u);
}

TEST(Engine, MissingCommandsHoldThenCentreTheValveOfThatJointOnly) {
  pe::Engine e(linear_joints(0.5), kTimeout, kTs);
  e.advance(all(0, 0.02));
  for (int i = 1; i <= kTimeout + 1; ++i) {
    auto f = all(static_cast<std::uint64_t>(i), 0.02);
    f[4].reset();  // joint 5 falls silent
    e.advance(f);
  }
  EXPECT_DOUBLE_EQ(e.decisions()[4].spool, 0.0);
  EXPECT_EQ(e.decisions()[4].flags, pe::kValveHeld | pe::kCommandTimeout);
  EXPECT_EQ(e.readings()[4].flags & pe::kValveHeld, pe::kValveHeld);
  EXPECT_DOUBLE_EQ(e.decisions()[0].spool, 0.02);
  EXPECT_EQ(e.guard(5).counters().missing, static_cast<std::uint64_t>(kTimeout + 1));
}

TEST(Engine, NonlinearJointReportsPressuresAndMovesWithTheSpool) {
  pl::NonlinearCylinderParams p;
  const double x0 = 0.5;
  auto j = pe::JointModel::nonlinear(p, kTs, x0);
  const auto at_rest = j.reading();
  EXPECT_DOUBLE_EQ(at_rest.position, x0);
  EXPECT_GT(at_rest.pressure_a, 0.0);
  for (int k = 0; k < 200; ++k) j.step(0.5);  // half spool, extending, for 0.2 s
  EXPECT_GT(j.reading().position, x0);
  EXPECT_GT(j.reading().velocity, 0.0);
}

TEST(Recorder, CsvRoundTripsEveryDoubleExactlyAndNeverGrows) {
  pe::Recorder r(2);
  pe::Recorder::Row row{};
  row.tick = 7;
  row.t_s = 0.007;
  row.joints[0] = {0.1 + 1e-17, 1.0 / 3.0, -2.0 / 7.0, std::nan(""), 0.2, 5};
  EXPECT_TRUE(r.add(row));
  EXPECT_TRUE(r.add(row));
  EXPECT_FALSE(r.add(row));  // capacity 2: dropped, not reallocated
  EXPECT_EQ(r.dropped(), 1u);
  const auto path =
      std::filesystem::temp_directory_path() / ("rec-" + std::to_string(::getpid()) + ".csv");
  ASSERT_EQ(r.write_csv(path), "");
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  EXPECT_EQ(header.substr(0, 27), "tick,t_s,q1,v1,u1,r1,sp1,f1");
  // The third field is q1: strtod of the printed text gives back the same double.
  auto field = [&](int n) {
    size_t pos = 0;
    for (int i = 0; i < n; ++i) pos = line.find(',', pos) + 1;
    return line.substr(pos, line.find(',', pos) - pos);
  };
  EXPECT_EQ(std::strtod(field(2).c_str(), nullptr), row.joints[0].q);
  EXPECT_EQ(std::strtod(field(3).c_str(), nullptr), row.joints[0].v);
  EXPECT_EQ(field(5), "nan");
  std::filesystem::remove(path);
}
