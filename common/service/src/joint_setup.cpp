#include "bolter/services/joint_setup.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "bolter/analysis/mode.hpp"
#include "bolter/analysis/tuning.hpp"
#include "bolter/plant/cylinder_presets.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/linearization.hpp"

namespace bolter::services {

namespace {

[[noreturn]] void fail(const config::JointConfig& j, const std::string& what) {
  throw SetupError(fmt::format("joint {} ({}): {}", j.id, j.name, what));
}

plant::HydraulicCylinderParams hydraulic_of(const config::PhysicalParams& p) {
  plant::HydraulicCylinderParams h;
  h.stroke_m = p.stroke_m;
  h.bore_m = p.bore_m;
  h.rod_m = p.rod_m;
  h.area = plant::PistonArea::kAnnulus;
  h.bulk_modulus_pa = p.bulk_modulus_pa;
  h.mass_kg = p.load_mass_kg;
  h.area_gradient_m = p.valve_area_gradient_m;
  h.valve_pressure_drop_pa = p.valve_rated_pressure_drop_pa;
  h.density_kg_m3 = p.oil_density_kg_m3;
  h.damping_ratio = p.damping_ratio;
  return h;
}

const config::PhysicalParams& physical_of(const config::JointConfig& j) {
  if (!j.plant.physical) fail(j, "the plant preset has no physical parameters");
  return *j.plant.physical;
}

}  // namespace

shaping::ShaperType shaping_type(config::ShaperType t) {
  switch (t) {
    case config::ShaperType::kZv:
      return shaping::ShaperType::kZv;
    case config::ShaperType::kZvd:
      return shaping::ShaperType::kZvd;
    case config::ShaperType::kZvdd:
      return shaping::ShaperType::kZvdd;
    case config::ShaperType::kEi:
      return shaping::ShaperType::kEi;
    case config::ShaperType::kEi2:
      return shaping::ShaperType::kEi2Hump;
    case config::ShaperType::kEi3:
      return shaping::ShaperType::kEi3Hump;
    case config::ShaperType::kMzv:
      return shaping::ShaperType::kMzv;
    case config::ShaperType::kNone:
      break;
  }
  return shaping::ShaperType::kZvd;
}

namespace {

// The emulator's cylinder: common/plant's Table 1 cylinder (16 MPa supply, 1 mm spool, friction
// for Table 1's damping ratio at mid-stroke) with the file's physical parameters on top.
plant::NonlinearCylinderParams cylinder_of(const config::JointConfig& j) {
  const auto& ph = physical_of(j);
  auto c = plant::table1_cylinder();
  c.stroke_m = ph.stroke_m;
  c.area_a_m2 = std::numbers::pi * ph.bore_m * ph.bore_m / 4.0;
  c.area_b_m2 = std::numbers::pi * (ph.bore_m * ph.bore_m - ph.rod_m * ph.rod_m) / 4.0;
  c.bulk_modulus_pa = ph.bulk_modulus_pa;
  c.density_kg_m3 = ph.oil_density_kg_m3;
  c.mass_kg = ph.load_mass_kg;
  c.area_gradient_m = ph.valve_area_gradient_m;
  c.initial_position_m = 0.5 * ph.stroke_m;
  // The friction is chosen on the valve without overlap (the linearisation is taken beyond the
  // dead band either way); the overlap then removes the flow of the first db of spool travel.
  c = plant::with_damping_ratio(c, ph.damping_ratio, 0.5 * ph.stroke_m);
  c.deadband = j.plant.valve_overlap;
  return c;
}

}  // namespace

TunedGains tuned_gains(const plant::LinearPlant& plant, controller::ControllerType type,
                       double wcg_rad_s, double phase_margin_deg,
                       const analysis::IntegralSpec& integral) {
  TunedGains out;
  analysis::TuningResult r;
  try {
    switch (type) {
      case controller::ControllerType::kFoPd:
        r = analysis::tune_fopd(plant, wcg_rad_s, phase_margin_deg);
        break;
      case controller::ControllerType::kPd:
        r = analysis::tune_pd(plant, wcg_rad_s, phase_margin_deg);
        break;
      case controller::ControllerType::kFoPid:
        r = analysis::tune_fopid(plant, wcg_rad_s, phase_margin_deg, integral);
        break;
      case controller::ControllerType::kPid:
        r = analysis::tune_pid(plant, wcg_rad_s, phase_margin_deg, {integral.corner_ratio, 1.0});
        break;
    }
  } catch (const std::invalid_argument& e) {
    out.error = fmt::format("tuning (wcg {} rad/s, phase margin {} deg): {}", wcg_rad_s,
                            phase_margin_deg, e.what());
    return out;
  }
  if (!r.feasible) {
    out.error = fmt::format("tuning (wcg {} rad/s, phase margin {} deg) is infeasible: {}",
                            wcg_rad_s, phase_margin_deg, r.reason);
    return out;
  }
  out.gains = r.gains;
  out.summary =
      fmt::format("tuned for wcg {} rad/s, phase margin {} deg (achieved {:.3f} rad/s, {:.2f} deg)",
                  wcg_rad_s, phase_margin_deg, r.gain_crossover_rad_s, r.phase_margin_deg);
  return out;
}

plant::LinearPlant design_plant_of(const config::JointConfig& j) {
  plant::LinearPlant p;
  if (j.plant.model == config::PlantModel::kNonlinear) {
    // The cylinder's small-signal model at its rest point at mid-stroke, per unit of
    // normalised command (opening = command x spool_max_m).
    const auto c = cylinder_of(j);
    const plant::NonlinearCylinder cyl(c);
    const auto op = plant::find_rest_point(cyl, 0.5 * c.stroke_m);
    p = op ? plant::linearize_numerically(cyl, *op).plant
           : plant::linearize_analytically(c, 0.5 * c.stroke_m).plant;
    p.velocity_gain *= c.spool_max_m;
  } else {
    switch (j.plant.preset) {
      case config::PlantPreset::kPaper:
        p = plant::paper_plant();
        break;
      case config::PlantPreset::kTable1:
        p = plant::table1_plant();
        break;
      case config::PlantPreset::kCustom:
        if (!j.plant.linear) fail(j, "plant preset custom without a linear model");
        p = *j.plant.linear;
        break;
      case config::PlantPreset::kPhysical:
        p = plant::derive_linear(hydraulic_of(physical_of(j))).plant;
        break;
    }
  }
  p.velocity_gain *= j.plant.gain_scale;
  return p;
}

JointSetup joint_setup(const config::JointConfig& j, WithShaper with_shaper) {
  JointSetup s;
  s.id = j.id;
  s.name = j.name;
  s.ts_s = j.sample_time_s;
  s.model = j.plant.model;
  s.timeouts = j.timeouts;
  s.shaper_tolerance = j.shaper.tolerance;
  try {
    s.design_plant = design_plant_of(j);
  } catch (const std::invalid_argument& e) {
    fail(j, fmt::format("plant: {}", e.what()));
  }

  const auto& lc = j.plant.load;
  s.load = {lc.force_n, lc.step_time_s, lc.step_force_n, lc.payload_mass_kg};
  if (j.plant.model == config::PlantModel::kNonlinear) {
    try {
      s.cylinder = plant::with_load(cylinder_of(j), s.load);
    } catch (const std::invalid_argument& e) {
      fail(j, fmt::format("nonlinear cylinder: {}", e.what()));
    }
  } else {
    // Known even without a load: the emulator builds the load path then, so that a running
    // plant can take a CHANGE_LOAD.
    if (lc.moving_mass_kg)
      s.load_moving_mass_kg = *lc.moving_mass_kg;
    else if (j.plant.physical)
      s.load_moving_mass_kg = j.plant.physical->load_mass_kg;
    else if (s.load.any())
      fail(j, "plant.load on the linear model needs plant.load.moving_mass_kg");
  }

  // Controller: gains from the file or from the tuner.
  auto& cp = s.controller;
  cp.sample_time_s = j.sample_time_s;
  cp.output_min = j.controller.output_min;
  cp.output_max = j.controller.output_max;
  cp.deadband_jump = j.controller.deadband_jump;
  cp.deadband_window_m = j.controller.deadband_window_m;
  cp.anti_windup = controller::AntiWindup::kClamping;
  cp.approximation = j.controller.approximation;
  if (const auto* g = j.controller.gains()) {
    cp.gains = *g;
    s.gains_source = "file";
  } else {
    const auto* t = j.controller.tuning();
    auto r = tuned_gains(s.design_plant, j.controller.type, t->wcg_rad_s, t->phase_margin_deg,
                         {t->integral_corner_ratio, t->integral_order});
    if (!r.gains) fail(j, r.error);
    cp.gains = *r.gains;
    s.gains_source = std::move(r.summary);
  }
  if (const auto err = controller::validate(cp); !err.empty())
    fail(j, fmt::format("controller: {}", err));
  {  // the gains always: a running controller may switch the feed-forward on (CHANGE_FEEDFORWARD)
    const auto& m = s.design_plant;
    s.feedforward = controller::FeedForwardParams::for_plant(
        m.velocity_gain, m.omega_h, m.zeta_h, j.controller.feedforward,
        j.controller.feedforward_ramp_s, j.sample_time_s);
  }

  // Shaper.
  if (with_shaper == WithShaper::kNo) {
    s.shaper_source = "not designed here";
  } else if (j.shaper.type == config::ShaperType::kNone) {
    s.shaper_source = "none (pass-through)";
  } else {
    const auto type = shaping_type(j.shaper.type);
    try {
      if (j.shaper.mode) {
        s.shaper = shaping::design_shaper(type, j.shaper.mode->omega_rad_s, j.shaper.mode->zeta,
                                          j.shaper.tolerance);
        s.shaper_source = "explicit mode";
      } else {
        s.shaper =
            analysis::design_shaper_for_loop(s.design_plant, cp.gains, type, j.shaper.tolerance);
        s.shaper_source = "auto: the closed loop's dominant oscillatory mode";
      }
    } catch (const std::exception& e) {
      fail(j, fmt::format("shaper {}: {}", config::to_string(j.shaper.type), e.what()));
    }
  }
  return s;
}

analysis::StabilityReport stability_of(const JointSetup& s) {
  return analysis::analyze_stability(s.design_plant, s.controller.gains);
}

std::string instability_reason(const JointSetup& s, const analysis::StabilityReport& r) {
  if (r.stable && !r.marginal) return "";
  std::string roots;
  for (size_t i = 0; i < r.rhp_roots.size() && i < 4; ++i)
    roots += fmt::format("{}{:.4g}{:+.4g}j", i ? ", " : "", r.rhp_roots[i].real(),
                         r.rhp_roots[i].imag());
  const auto& g = s.controller.gains;
  return fmt::format(
      "joint {} ({}): the {} gains kp={} kd={} mu={} give an {} closed loop on its plant model "
      "(Kv={}, wh={} rad/s, zeta={}): {} closed-loop pole(s) in the right half plane{}{}",
      s.id, s.name, controller::type_name(g.type), g.kp, g.kd, g.mu,
      r.marginal ? "marginally stable" : "unstable", s.design_plant.velocity_gain,
      s.design_plant.omega_h, s.design_plant.zeta_h, r.rhp_root_count,
      roots.empty() ? "" : " (" + roots + ")", r.note.empty() ? "" : "; " + r.note);
}

simulation::JointLoopConfig loop_config(const JointSetup& s, double initial_position) {
  if (s.model != config::PlantModel::kLinear)
    throw SetupError(
        fmt::format("joint {} ({}): the monolithic loop models linear plants only", s.id, s.name));
  simulation::JointLoopConfig c;
  c.plant = s.design_plant;
  c.controller = s.controller;
  c.shaper = s.shaper;
  c.ts_s = s.ts_s;
  c.initial_position = initial_position;
  c.feedforward = s.feedforward;
  return c;
}

std::array<double, config::kJointCount> initial_positions(const config::Params& params,
                                                          const std::string& pose_name) {
  std::array<double, config::kJointCount> x{};
  if (!pose_name.empty()) {
    const auto* pose = params.find_pose(pose_name);
    if (!pose) {
      std::string known;
      for (const auto& p : params.poses) known += (known.empty() ? "" : ", ") + p.name;
      throw SetupError(fmt::format("{}: unknown pose '{}' (known: {})", params.source, pose_name,
                                   known.empty() ? "none" : known));
    }
    return pose->position_m;
  }
  for (int j = 0; j < config::kJointCount; ++j) {
    const auto& l = params.joints[static_cast<size_t>(j)].limits;
    x[static_cast<size_t>(j)] = 0.5 * (l.position_min_m + l.position_max_m);
  }
  return x;
}

}  // namespace bolter::services
