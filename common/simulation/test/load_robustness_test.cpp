// The load-robustness grid (load_robustness.hpp) and the judgement of the paper's load claim
// (load_claim.hpp): the grid's invariants against closed forms and the models' own relations,
// the verdict against synthetic figures.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/discrete_linear_plant.hpp"
#include "bolter/plant/linearization.hpp"
#include "bolter/plant/load.hpp"
#include "bolter/simulation/joint_loop.hpp"
#include "bolter/simulation/load_claim.hpp"
#include "bolter/simulation/load_robustness.hpp"

namespace bs = bolter::simulation;
namespace bp = bolter::plant;

namespace {

// A reduced grid (every law, shaper, feed-forward and plant; two payloads, two gains) that runs
// in well under a second: the whole grid differs only in the number of scales.
bs::LoadGridSpec reduced() {
  bs::LoadGridSpec s;
  s.payload_scales = {1.0, 1.5};
  s.gain_scales = {0.7, 1.0};
  s.load_hold_s = 10.0;
  return s;
}

const bs::LoadGrid& grid() {
  static const bs::LoadGrid g = bs::run_load_grid(reduced());
  return g;
}

// Eq. 1 from the paper's printed coefficients, per unit command of a 1 mm valve:
// Kv = 45.1 m/s per m x 1e-3 m, wh = sqrt(436.81), zh = 0.04 wh / 2; m_t = Table 1's 2000 kg.
constexpr double kKv = 45.1e-3;
const double kWh = std::sqrt(436.81);
const double kZh = 0.04 * kWh / 2.0;
constexpr double kMt = 2000.0;

}  // namespace

TEST(LoadGrid, HasEveryCaseWithEveryMetricFiniteAndSettled) {
  const auto& g = grid();
  const auto& s = g.spec;
  ASSERT_EQ(g.results.size(), s.laws.size() * s.zvd.size() * s.feedforward.size() *
                                  s.plants.size() * s.payload_scales.size() * s.gain_scales.size());
  for (const auto law : s.laws)
    for (const bool z : s.zvd)
      for (const bool ff : s.feedforward)
        for (const auto k : s.plants)
          for (const double p : s.payload_scales)
            for (const double gs : s.gain_scales) {
              const auto& m = g.at({law, z, ff, k, p, gs}).m;
              const auto name = bs::law_name(law) + " " + bs::plant_name(k);
              EXPECT_TRUE(m.finite) << name;
              EXPECT_TRUE(std::isfinite(m.overshoot_pct) && m.overshoot_pct >= 0.0) << name;
              ASSERT_TRUE(m.settling_time_s.has_value()) << name;
              // It cannot settle before the profile has brought the setpoint into the band.
              EXPECT_GT(*m.settling_time_s, 0.5 * g.move_duration_s) << name;
              EXPECT_GT(m.tracking_rms_m, 0.0) << name;
              // Settled within the 2 % band by the end of the record.
              EXPECT_LT(std::abs(m.final_error_m), 0.02 * s.move_m) << name;
              EXPECT_TRUE(std::isfinite(m.load_error_m)) << name;
            }
  EXPECT_THROW((void)g.at({bs::Law::kPd, false, false, bs::PlantKind::kLinear, 0.5, 1.0}),
               std::out_of_range);
}

// Final-value theorem on eq. 1 with its load term (load_loop_test.cpp derives it): under
// u = Kp (e + Kd s e) the error settles at e = -F c / (Kp Kv g), c = K_ce/A^2 = 2 zh/(wh m) for
// the moving mass m. A payload leaves c unchanged (zh ~ sqrt(m), wh ~ 1/sqrt(m): zh/(wh m) =
// zh_0 sqrt(s) sqrt(s) / (wh_0 s m_t) = zh_0 / (wh_0 m_t)), so the error is the same at every
// payload; it scales as 1/g. The loop's slowest mode decays within a second, so after 10 s the
// error is the closed form to far below 1e-6 of it.
TEST(LoadGrid, PdOnEq1SettlesAtTheClosedFormErrorUnderAConstantForce) {
  const auto& g = grid();
  const double kp = g.laws.at(0).tuning.gains.kp;
  ASSERT_EQ(g.laws.at(0).law, bs::Law::kPd);
  const double c = 2.0 * kZh / (kWh * kMt);
  for (const double p : g.spec.payload_scales) {
    for (const double gs : g.spec.gain_scales) {
      const double expected = -g.spec.load_force_n * c / (kp * kKv * gs);
      const auto& m = g.at({bs::Law::kPd, false, false, bs::PlantKind::kLinear, p, gs}).m;
      EXPECT_NEAR(m.load_error_m, expected, 1e-6 * std::abs(expected)) << p << " " << gs;
    }
  }
}

// The integral laws: C(0) = inf, so the final-value theorem gives e = 0; the slow mode is the
// integral's corner w_i = w_cg / 10 = 1.5 rad/s, so after 10 s (15 time constants, e^-15 = 3e-7)
// the error is bounded here by 1e-4 of PD's closed-form error (its amplitude is of that order).
TEST(LoadGrid, IntegralLawLeavesNoErrorUnderAConstantForce) {
  const auto& g = grid();
  const double c = 2.0 * kZh / (kWh * kMt);
  const double pd_error = g.spec.load_force_n * c / (g.laws.at(0).tuning.gains.kp * kKv);
  for (const auto k : g.spec.plants)
    for (const double p : g.spec.payload_scales)
      for (const double gs : g.spec.gain_scales) {
        const auto& m = g.at({bs::Law::kFoPid, false, false, k, p, gs}).m;
        EXPECT_LT(std::abs(m.load_error_m), 1e-4 * pd_error) << bs::plant_name(k) << p << gs;
      }
}

// The velocity feed-forward 1/Kv removes the ramp error v/(Kp Kv) that a type-1 loop keeps while
// the setpoint cruises (controller/feed_forward.hpp): on eq. 1 the RMS error over the move is
// smaller with it for every law, shaper, payload and gain.
TEST(LoadGrid, FeedForwardReducesTheTrackingErrorOnEq1) {
  const auto& g = grid();
  for (const auto law : g.spec.laws)
    for (const bool z : g.spec.zvd)
      for (const double p : g.spec.payload_scales)
        for (const double gs : g.spec.gain_scales) {
          const auto& off = g.at({law, z, false, bs::PlantKind::kLinear, p, gs}).m;
          const auto& on = g.at({law, z, true, bs::PlantKind::kLinear, p, gs}).m;
          EXPECT_LT(on.tracking_rms_m, off.tracking_rms_m) << bs::law_name(law) << z << p << gs;
        }
}

// The payload on eq. 1: omega_h^2 ~ 1/m, zeta_h ~ sqrt(m), Kv unchanged (load.hpp): m = 1.5 m_t
// gives omega_h sqrt(2/3), zeta_h sqrt(1.5); m = m_t/2 gives omega_h sqrt(2), zeta_h/sqrt(2), and
// adding the difference back as a payload gives the nominal plant.
TEST(LoadGrid, PayloadScalesEq1AsTheMovingMass) {
  const bp::LinearPlant p = bp::LinearPlant::from_coefficients(kKv, 1.0 / 436.81, 0.04);
  const auto heavy = bp::at_moving_mass(p, kMt, 1.5 * kMt);
  EXPECT_NEAR(heavy.omega_h, kWh * std::sqrt(2.0 / 3.0), 1e-12 * kWh);
  EXPECT_NEAR(heavy.zeta_h, kZh * std::sqrt(1.5), 1e-12);
  const auto light = bp::at_moving_mass(p, kMt, 1000.0);
  EXPECT_NEAR(light.omega_h, kWh * std::sqrt(2.0), 1e-12 * kWh);
  EXPECT_NEAR(light.zeta_h, kZh / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(light.velocity_gain, kKv);
  const auto back = bp::with_payload(light, 1000.0, 1000.0);
  EXPECT_NEAR(back.omega_h, p.omega_h, 1e-12 * p.omega_h);
  EXPECT_NEAR(back.zeta_h, p.zeta_h, 1e-12);
  EXPECT_THROW((void)bp::at_moving_mass(p, kMt, 0.0), std::invalid_argument);
}

// One tuning serves both plants because the nominal cylinder's small-signal model at mid-stroke
// (the analytic linearisation, no differentiation of the code) is the grid's eq. 1 per unit
// command; the grid's gain and payload act on it as stated: area gradient x 1.3 -> Kv x 1.3,
// mass x 1.5 -> omega_h / sqrt(1.5).
TEST(LoadGrid, CylinderIsEq1InTheSmallAndTakesTheGainAndPayloadAsStated) {
  const auto& g = grid();
  const auto lin = [&](bp::NonlinearCylinderParams c) {
    auto p = bp::linearize_analytically(c, 0.5 * c.stroke_m).plant;
    p.velocity_gain *= c.spool_max_m;
    return p;
  };
  const auto nominal = lin(g.cylinder);
  EXPECT_NEAR(nominal.velocity_gain, g.nominal.velocity_gain, 1e-3 * g.nominal.velocity_gain);
  EXPECT_NEAR(nominal.omega_h, g.nominal.omega_h, 1e-3 * g.nominal.omega_h);
  EXPECT_NEAR(nominal.zeta_h, g.nominal.zeta_h, 1e-3);
  auto c = g.cylinder;
  c.area_gradient_m *= 1.3;
  EXPECT_NEAR(lin(c).velocity_gain, 1.3 * nominal.velocity_gain, 1e-9 * nominal.velocity_gain);
  c = g.cylinder;
  c.mass_kg *= 1.5;
  EXPECT_NEAR(lin(c).omega_h, nominal.omega_h / std::sqrt(1.5), 1e-6 * nominal.omega_h);
}

TEST(LoadGrid, RefusesABadSpecNamingTheField) {
  const auto refused = [](bs::LoadGridSpec s, const std::string& field) {
    try {
      (void)bs::run_load_grid(s);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto s = reduced();
  s.gain_scales = {};
  refused(s, "gain_scales");
  s = reduced();
  s.payload_scales = {-1.0};
  refused(s, "payload_scales");
  s = reduced();
  s.load_force_n = std::nan("");
  refused(s, "load_force_n");
  s = reduced();
  s.phase_margin_deg = 179.0;  // no law reaches it at 15 rad/s
  refused(s, "cannot be tuned");
}

// The loop's plant hooks: a JointLoop on the cylinder (or on eq. 1 with a load) is the plant
// under the commands it printed, stepped as the emulator steps it (opening u x spool_max_m, the
// force of tick k held over the tick): replaying the commands through a lone plant gives the
// same positions, bit for bit.
TEST(LoadGrid, LoopOnTheCylinderOrLoadedEq1IsThePlantUnderItsCommands) {
  const auto& g = grid();
  bs::JointLoopConfig cfg;
  cfg.plant = g.nominal;
  cfg.controller.gains = g.laws.at(1).tuning.gains;
  cfg.controller.sample_time_s = 1e-3;
  cfg.controller.output_min = -1.0;
  cfg.controller.output_max = 1.0;
  cfg.initial_position = 0.5;
  cfg.load = {800.0, 0.3, -400.0, 500.0};  // force, its step, payload
  cfg.load_moving_mass_kg = kMt;
  const auto positions = [&](const bs::JointLoopConfig& c, std::vector<double>& u) {
    bs::JointLoop loop(c);
    std::vector<double> y;
    for (int k = 0; k < 600; ++k) {
      const auto s = loop.tick(0.52);
      u.push_back(s.command);
      y.push_back(s.next_position);
    }
    return y;
  };
  {  // eq. 1 with the payload and the load path
    std::vector<double> u;
    const auto y = positions(cfg, u);
    const auto loaded = bp::with_payload(g.nominal, kMt, 500.0);
    const auto path = bp::linear_load_path(loaded, kMt + 500.0);
    bp::DiscreteLinearPlant plant(loaded, 1e-3);
    plant.set_load_path(path.compliance_m_s_n, path.lead_s);
    plant.reset(0.5);
    for (std::size_t k = 0; k < u.size(); ++k) {
      EXPECT_EQ(plant.step(u[k], cfg.load.force_at(static_cast<double>(k) * 1e-3)), y[k]) << k;
    }
  }
  {  // the cylinder: payload on its mass, the force as its external force
    cfg.cylinder = g.cylinder;
    std::vector<double> u;
    const auto y = positions(cfg, u);
    // The emulator's cylinder (plant::with_load: payload on the mass, the first force as its
    // external force, so it starts at rest under it), then the force of each tick.
    auto params = bp::with_load(g.cylinder, cfg.load);
    params.initial_position_m = 0.5;
    bp::NonlinearCylinder cyl(params);
    for (std::size_t k = 0; k < u.size(); ++k) {
      cyl.set_external_force(cfg.load.force_at(static_cast<double>(k) * 1e-3));
      EXPECT_EQ(cyl.step(u[k] * params.spool_max_m, 1e-3), y[k]) << k;
    }
    EXPECT_GT(std::abs(y.back() - 0.5), 0.01);  // it moved towards the setpoint
  }
}
