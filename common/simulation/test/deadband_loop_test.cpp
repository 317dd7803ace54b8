// The position loop (discrete controller -> nonlinear cylinder with spool overlap) at rest after
// a move: where it stalls without and with the controller's dead-band compensation
// (discrete_controller.hpp, c_k = J sat(e / e_w)).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bolter/controller/discrete_controller.hpp"
#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/nonlinear_cylinder.hpp"

namespace bc = bolter::controller;
namespace bp = bolter::plant;

namespace {

constexpr double kTs = 1e-3;
constexpr double kOverlap = 0.05;  // db: 5 % of spool travel passes no flow
constexpr double kKp = 50.0;       // normalised command per m of error
constexpr double kMove = 0.1;      // m

// The `paper` emulator preset (symmetric, ideal spool, eq. 1 at its null point: Kv = 45.1 1/s
// per m of opening, omega_h = 20.9 rad/s, zeta_h = 0.418) with the overlap.
bp::NonlinearCylinderParams overlapped_cylinder() {
  bp::NonlinearCylinderParams p = bp::paper_equivalent_cylinder();
  p.deadband = kOverlap;
  return p;
}

struct Outcome {
  double error_m = 0.0;   // r - y at the end
  double velocity = 0.0;  // m/s at the end
  double max_step = 0.0;  // largest |u_k - u_{k-1}| over the last second
  double last_command = 0.0;
};

// The timing contract's order (common/simulation README): y_k, u_k = C(r, y_k), the plant
// advanced over one tick with u_k (normalised, times the spool travel).
Outcome run(double jump, double window_m, double kd, double seconds) {
  bp::NonlinearCylinder cyl(overlapped_cylinder());
  const double x0 = cyl.position();
  const double r = x0 + kMove;
  bc::ControllerParams p;
  p.gains.type = bc::ControllerType::kPd;
  p.gains.kp = kKp;
  p.gains.kd = kd;
  p.sample_time_s = kTs;
  p.output_min = -1.0;
  p.output_max = 1.0;
  p.deadband_jump = jump;
  p.deadband_window_m = window_m;
  bc::DiscreteController c;
  EXPECT_TRUE(c.configure(p).ok());
  c.activate(x0, 0.0);
  Outcome o;
  const int ticks = static_cast<int>(seconds / kTs);
  double u_prev = 0.0;
  for (int k = 0; k < ticks; ++k) {
    const double u = c.update(r, cyl.position());
    if (k >= ticks - 1000) o.max_step = std::max(o.max_step, std::abs(u - u_prev));
    u_prev = u;
    cyl.step(u * cyl.params().spool_max_m, kTs);
  }
  o.error_m = r - cyl.position();
  o.velocity = cyl.state().velocity;
  o.last_command = u_prev;
  return o;
}

}  // namespace

// Rest set of the loop. At rest (v = 0, no load, a symmetric cylinder whose leakage holds both
// chambers at the same pressure when the valve is shut) the valve must pass no flow: the command
// lies inside the overlap, |u| <= db. With P control (the derivative of a constant error is 0 and
// the transfer bias has decayed) u = Kp e, so the loop can stall anywhere in |e| <= db / Kp =
// 0.05 / 50 = 1 mm. Approaching from one side with a loop gain Kp Kv' = 50 * 45.1e-3 / 0.95 =
// 2.4 1/s (Kv' the opening gain per unit command beyond the overlap, x_v,max Kv / (1 - db)),
// far below omega_h = 20.9 rad/s, the error decays like a first-order lag towards the edge of that
// set, e -> db/Kp from above; after 8 s (19 time constants of 0.42 s, from 0.1 m) it is within
// 0.1 um of it (measured 0.6 nm). So the command at the end is Kp e <= db + Kp 1e-7.
//
// With compensation J = db and window e_w: inside the window u = (Kp + J/e_w) e, outside
// |u| = Kp |e| + db > db (flow, no rest). So the rest set shrinks to
// |e| <= e_w db / (db + Kp e_w). With e_w = 0.25 mm: (Kp + J/e_w) = 250, bound 0.2 mm; the
// small-error loop gain 250 * 0.0475 = 11.9 1/s stays below eq. 1's P-control limit
// 2 zeta_h omega_h = 17.5 1/s, so the loop still settles.
TEST(DeadbandLoop, CompensationShrinksTheFinalPositioningErrorToTheWindowBound) {
  constexpr double kWindow = 2.5e-4;
  const double stall_without = kOverlap / kKp;                                // 1 mm
  const double stall_with = kWindow * kOverlap / (kOverlap + kKp * kWindow);  // 0.2 mm
  const Outcome off = run(0.0, kWindow, 0.0, 8.0);
  const Outcome on = run(kOverlap, kWindow, 0.0, 8.0);
  RecordProperty("final_error_without_m", std::to_string(off.error_m));
  RecordProperty("final_error_with_m", std::to_string(on.error_m));
  // Both at rest (below 1 um/s; measured 1e-9 and 4e-9 m/s).
  EXPECT_LT(std::abs(off.velocity), 1e-6);
  EXPECT_LT(std::abs(on.velocity), 1e-6);
  // Without: on the edge of the stall set, approached from the start side (e >= db/Kp).
  EXPECT_GE(off.error_m, stall_without);
  EXPECT_LE(off.error_m, stall_without + 1e-7);
  // With: inside its smaller rest set, so smaller than without by the ratio of the two bounds,
  // (db/Kp) / (e_w db/(db + Kp e_w)) = 1 + db/(Kp e_w) = 5.
  EXPECT_LE(std::abs(on.error_m), stall_with);
  EXPECT_LT(std::abs(on.error_m), off.error_m / 5.0);
  // The command: on the overlap's edge without (still closing it), inside it with.
  EXPECT_LE(std::abs(off.last_command), kOverlap + kKp * 1e-7);
  EXPECT_LE(std::abs(on.last_command), kOverlap);
}

// The same with a derivative term (PD, Kd = 0.05 s): the derivative of the error vanishes at
// rest, so the rest sets are the P law's, and the compensated loop again ends inside its bound.
// The derivative slows the approach to the edge to a time constant of about
// (1 + Kp Kv' Kd) / (Kp Kv') = 0.47 s: after 8 s within 0.1 um (measured 13 nm).
TEST(DeadbandLoop, CompensationWithADerivativeTermEndsInsideTheSameRestSet) {
  constexpr double kWindow = 2.5e-4;
  const double stall_without = kOverlap / kKp;
  const double stall_with = kWindow * kOverlap / (kOverlap + kKp * kWindow);
  const Outcome off = run(0.0, kWindow, 0.05, 8.0);
  const Outcome on = run(kOverlap, kWindow, 0.05, 8.0);
  EXPECT_LT(std::abs(off.velocity), 1e-6);
  EXPECT_LT(std::abs(on.velocity), 1e-6);
  EXPECT_GE(off.error_m, stall_without);
  EXPECT_LE(off.error_m, stall_without + 1e-7);
  EXPECT_LE(std::abs(on.error_m), stall_with);
  EXPECT_LT(std::abs(on.error_m), off.error_m / 5.0);
}

// No chatter at rest: the compensation is a continuous function of the error, so once the loop
// has settled the command moves by less than (Kp + J/e_w) times the error's change per tick,
// which is zero at rest; a sign-switched jump would flip between +-J (a step of 2 J = 0.1).
TEST(DeadbandLoop, CompensatedCommandDoesNotChatterAtRest) {
  const Outcome on = run(kOverlap, 2.5e-4, 0.0, 8.0);
  EXPECT_LT(on.max_step, 1e-3 * kOverlap);
}
