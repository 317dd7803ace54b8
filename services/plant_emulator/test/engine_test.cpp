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

TEST(Engine, EachJointHoldsAfterItsOwnTimeout) {
  // Joint j (1..6) times out after j ticks without commands: all fall silent at once, and after
  // t silent ticks exactly the joints with a timeout below t are held.
  pe::Engine e(linear_joints(0.5), std::array<int, pe::kJointCount>{1, 2, 3, 4, 5, 6}, kTs);
  e.advance(all(0, 0.02));
  for (int t = 1; t <= 7; ++t) {
    e.advance({});
    for (int j = 1; j <= pe::kJointCount; ++j) {
      const bool held =
          (e.decisions()[static_cast<std::size_t>(j - 1)].flags & pe::kCommandTimeout) != 0;
      EXPECT_EQ(held, t > j) << "joint " << j << " after " << t << " silent ticks";
    }
  }
}

TEST(Engine, EmergencyStopCentresEveryValveWhateverTheCommandsSayUntilReleased) {
  constexpr double kPush = 0.01;  // a command that moves every joint
  // Eq. 1 with the valve centred: the velocity decays with the flow dynamics' envelope
  // exp(-zeta_h omega_h t), zeta_h omega_h = 0.418 * 20.9 = 8.7 1/s: to < 1 % in 0.53 s.
  constexpr std::uint64_t kHeldTicks = 800;  // 0.8 s: exp(-7.0) = 9e-4
  pe::Engine e(linear_joints(0.3), kTimeout, kTs);
  for (std::uint64_t k = 0; k < 20; ++k) e.advance(all(k, kPush));
  const double v_at_stop = e.readings()[0].velocity;
  ASSERT_GT(std::abs(v_at_stop), 0.0);
  e.set_emergency_stop(true);
  for (std::uint64_t k = 20; k < 20 + kHeldTicks; ++k) {
    e.advance(all(k, kPush));
    for (std::size_t j = 0; j < pe::kJointCount; ++j) {
      EXPECT_EQ(e.decisions()[j].spool, 0.0);
      EXPECT_TRUE(e.readings()[j].flags & pe::kValveHeld);
      EXPECT_TRUE(e.readings()[j].flags & pe::kEmergencyStop);  // tells it from other holds
    }
  }
  for (std::size_t j = 0; j < pe::kJointCount; ++j)
    EXPECT_LT(std::abs(e.readings()[j].velocity), 0.01 * std::abs(v_at_stop)) << "joint " << j + 1;
  EXPECT_EQ(e.emergency_stop_ticks(), kHeldTicks);
  // Released: the commands act again, without a timeout flag (they kept arriving).
  e.set_emergency_stop(false);
  const double before = e.readings()[0].position;
  for (std::uint64_t k = 20 + kHeldTicks; k < 120 + kHeldTicks; ++k) e.advance(all(k, kPush));
  EXPECT_EQ(e.decisions()[0].spool, kPush);
  EXPECT_EQ(e.readings()[0].flags & (pe::kValveHeld | pe::kCommandTimeout | pe::kEmergencyStop),
            0u);
  EXPECT_GT(std::abs(e.readings()[0].position - before), 1e-3);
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
