// The dead-band bracket (deadband.hpp) on records of the nonlinear cylinder with a known spool
// overlap, and on a plant without one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolter/controller/discrete_controller.hpp"
#include "bolter/identification/deadband.hpp"
#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"

namespace bi = bolter::identification;
namespace bp = bolter::plant;

namespace {

constexpr double kTs = 1e-3;
constexpr double kOverlap = 0.05;  // db, fraction of spool travel
constexpr double kRate = 0.02;     // rho: sweep rate of the normalised command, 1/s
constexpr double kTau = 0.005;     // first-order spool time constant, s

// The `paper` emulator preset (symmetric: no creep with the valve shut) with a 5 ms first-order
// spool and the overlap. Its null-point linearisation is eq. 1 as printed: Kv = 45.1 (m/s per m
// of opening), omega_h = 20.9 rad/s, zeta_h = 0.418.
bp::NonlinearCylinderParams overlapped() {
  bp::NonlinearCylinderParams p = bp::paper_equivalent_cylinder();
  p.deadband = kOverlap;
  p.spool = bp::SpoolModel::kFirstOrder;
  p.spool_time_constant_s = kTau;
  return p;
}

// Position per normalised command per s beyond the overlap: x_v,max Kv / (1 - db).
double gain_beyond_overlap() { return 1e-3 * 45.1 / (1.0 - kOverlap); }

// After `hold_s` at zero command a triangle 0 -> +0.1 -> -0.1 -> 0 at kRate, the record in the
// sample convention (u[k] held over [k, k+1), y[k] at k), the command in normalised units as the
// recordings carry it.
bi::Record sweep_record(const bp::NonlinearCylinderParams& p, double hold_s = 0.0) {
  bp::NonlinearCylinder cyl(p);
  bi::Record r{kTs, {}, {}};
  const double peak = 0.1, t_end = hold_s + 4.0 * peak / kRate;
  for (int k = 0; k * kTs < t_end; ++k) {
    const double t = k * kTs, a = kRate * std::max(t - hold_s, 0.0);
    const double u = a < peak ? a : a < 3.0 * peak ? 2.0 * peak - a : a - 4.0 * peak;
    r.u.push_back(u);
    r.y.push_back(cyl.position());
    cyl.step(u * p.spool_max_m, kTs);
  }
  return r;
}

}  // namespace

// The bracket on a slow sweep, with the bounds derived from the sweep:
//  * upper: the onset is detected when the displacement over the last window H' = 0.2 s exceeds
//    v_rest H'. After the spool passes db (it lags the command by tau) the speed grows like
//    Kv' rho (t - t_c - 2 zeta_h/omega_h) (eq. 1's velocity lag behind a ramp, 0.040 s); its
//    window average is the value at the window's middle, so detection happens
//    H'/2 + v_rest/(Kv' rho) after that lag, and the command then is at most
//    db + rho (tau + 2 zeta_h/omega_h + H'/2 + Ts) + v_rest / Kv' = db + 3.1e-3 (Kv' = 0.0475);
//    2 v_rest / Kv' is allowed for the mode's transient on top of the ramp's lag.
//  * lower: the last rest window on the way up ends about when the window's average speed reaches
//    v_rest; the bracket takes the oldest command of the 2H' before it, rho 2 H' earlier, and
//    subtracts 2 v_rest/Kv': so db - lower <= 2 H' rho + 2 v_rest / Kv' = 8.4e-3.
//  * and db itself in [lower, upper] (what the bracket claims).
TEST(DeadbandEstimate, BracketsAKnownOverlapFromASlowSweep) {
  bi::DeadbandOptions o;
  o.velocity_gain = gain_beyond_overlap();
  const bi::DeadbandEstimate e = bi::estimate_deadband(sweep_record(overlapped()), o);
  ASSERT_TRUE(e.determined) << e.message;
  RecordProperty("bracket", bi::format_deadband(e));
  EXPECT_GE(e.onsets, 2u);  // one per direction
  EXPECT_LE(e.lower, kOverlap);
  EXPECT_GE(e.upper, kOverlap);
  const double v = o.rest_speed_m_s, kv = gain_beyond_overlap(), w = o.window_s;
  EXPECT_LE(e.upper - kOverlap, kRate * (kTau + 2.0 * 0.418 / 20.9 + w / 2 + kTs) + 2 * v / kv);
  EXPECT_LE(kOverlap - e.lower, 2.0 * w * kRate + 2.0 * v / kv);
  EXPECT_NEAR(e.value, kOverlap, 0.5 * (e.upper - e.lower));
  EXPECT_NE(bi::format_deadband(e).find("deadband"), std::string::npos);
}

// Without an overlap the joint rests only while the command is 0 (1 s before the sweep) and
// starts as soon as the sweep does: one onset, whose command is the lag above with db = 0, and no
// rest under a non-zero command (lower bracket 0, "only an upper bound").
TEST(DeadbandEstimate, ValveWithoutOverlapGivesAnUpperBracketNearZero) {
  bp::NonlinearCylinderParams p = overlapped();
  p.deadband = 0.0;
  bi::DeadbandOptions o;
  o.velocity_gain = 1e-3 * 45.1;
  const bi::DeadbandEstimate e = bi::estimate_deadband(sweep_record(p, 1.0), o);
  EXPECT_FALSE(e.determined);
  EXPECT_EQ(e.rest_windows, 0u);
  EXPECT_EQ(e.lower, 0.0);
  ASSERT_GE(e.onsets, 1u) << e.message;
  EXPECT_GT(e.upper, 0.0);
  EXPECT_LE(e.upper, kRate * (kTau + 2.0 * 0.418 / 20.9 + o.window_s / 2 + kTs) +
                         2 * o.rest_speed_m_s / o.velocity_gain);
  EXPECT_NE(e.message.find("only an upper bound"), std::string::npos) << e.message;
}

// A closed-loop record (P law, a 0.1 m step): the move starts with the command at its limit
// (upper bracket 1: uninformative, and honest), and the loop stalls at rest with |Kp e| just
// inside the overlap (deadband_loop_test in common/simulation derives e -> db/Kp), which pins
// the lower bracket within 2 v_rest/Kv' + 1e-3 of db (the stall's command approaches db from
// above, within 1e-3 after the 6 s run).
TEST(DeadbandEstimate, ClosedLoopStallPinsTheLowerBracket) {
  const bp::NonlinearCylinderParams p = overlapped();
  bp::NonlinearCylinder cyl(p);
  bolter::controller::ControllerParams cp;
  cp.gains.type = bolter::controller::ControllerType::kPd;
  cp.gains.kp = 50.0;
  cp.gains.kd = 0.0;
  cp.output_min = -1.0;
  cp.output_max = 1.0;
  bolter::controller::DiscreteController c;
  ASSERT_TRUE(c.configure(cp).ok());
  const double x0 = cyl.position(), r = x0 + 0.1;
  c.activate(x0, 0.0);
  bi::Record rec{kTs, {}, {}};
  for (int k = 0; k < 500; ++k) {  // at rest before the move
    rec.u.push_back(0.0);
    rec.y.push_back(cyl.position());
    cyl.step(0.0, kTs);
  }
  for (int k = 0; k < 6000; ++k) {
    const double u = c.update(r, cyl.position());
    rec.u.push_back(u);
    rec.y.push_back(cyl.position());
    cyl.step(u * p.spool_max_m, kTs);
  }
  bi::DeadbandOptions o;
  o.velocity_gain = gain_beyond_overlap();
  const bi::DeadbandEstimate e = bi::estimate_deadband(rec, o);
  ASSERT_TRUE(e.determined) << e.message;
  EXPECT_EQ(e.upper, 1.0);
  EXPECT_LE(e.lower, kOverlap);
  EXPECT_GE(e.lower, kOverlap - 2.0 * o.rest_speed_m_s / o.velocity_gain - 1e-3);
}

TEST(DeadbandEstimate, BadRecordsAndOptionsAreRejectedWithTheProblemNamed) {
  const bi::Record ok = sweep_record(overlapped());
  auto rejects = [](const bi::Record& r, const bi::DeadbandOptions& o, const std::string& what) {
    try {
      bi::estimate_deadband(r, o);
      ADD_FAILURE() << "accepted; expected: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  bi::DeadbandOptions o;
  o.rest_speed_m_s = 0.0;
  rejects(ok, o, "rest_speed_m_s");
  o = {};
  o.window_s = 1e-5;
  rejects(ok, o, "window_s");
  o = {};
  bi::Record short_record{kTs, {0.0, 0.1}, {0.0, 0.0}};
  rejects(short_record, o, "shorter than three windows");
  bi::Record nan = ok;
  nan.y[10] = std::nan("");
  rejects(nan, o, "non-finite value at sample 10");
}
