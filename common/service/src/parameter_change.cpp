#include "bolter/services/parameter_change.hpp"

#include <fmt/format.h>

#include <cmath>
#include <exception>

#include "bolter/analysis/mode.hpp"
#include "bolter/config/schema.hpp"

namespace bolter::services {

namespace {

ChangeDecision refuse(std::string reason) {
  ChangeDecision d;
  d.reason = std::move(reason);
  return d;
}

// A given value must be finite; nullopt keeps `current`.
bool take(const std::optional<double>& given, const char* name, double& value, std::string& error) {
  if (!given) return true;
  if (!std::isfinite(*given)) {
    error = fmt::format("{} must be a finite number, got {}", name, *given);
    return false;
  }
  value = *given;
  return true;
}

}  // namespace

ChangeDecision evaluate_change(const JointSetup& current, const ChangeRequest& request) {
  JointSetup candidate = current;
  auto& gains = candidate.controller.gains;
  std::string source;
  if (request.kind == ChangeKind::kSetGains) {
    if (!request.kp && !request.kd && !request.mu) return refuse("set: no gain given");
    std::string error;
    if (!take(request.kp, "kp", gains.kp, error) || !take(request.kd, "kd", gains.kd, error) ||
        !take(request.mu, "mu", gains.mu, error))
      return refuse(error);
    // The law's signs: a negative gain is a typo here, not a design (the analysis would refuse
    // it as unstable, less plainly).
    if (!(gains.kp > 0.0)) return refuse(fmt::format("kp must be > 0, got {}", gains.kp));
    if (!(gains.kd >= 0.0)) return refuse(fmt::format("kd must be >= 0, got {}", gains.kd));
    if (request.mu && !controller::is_fractional(gains.type) && gains.mu != 1.0)
      return refuse(fmt::format("mu applies to fractional laws only; this joint runs {}",
                                controller::type_name(gains.type)));
    source = "set";
  } else {
    // A law with an integral keeps its order; its corner is the tuner's default ratio.
    auto tuned = tuned_gains(current.design_plant, gains.type, request.wcg_rad_s,
                             request.phase_margin_deg, {.lambda = gains.lambda});
    if (!tuned.gains) return refuse(tuned.error);
    // The tuner gives the law's gains; the filter and the integral's order stay the joint's.
    gains.kp = tuned.gains->kp;
    gains.kd = tuned.gains->kd;
    gains.mu = tuned.gains->mu;
    gains.ki = tuned.gains->ki;
    source = std::move(tuned.summary);
  }
  if (const auto err = controller::validate(candidate.controller); !err.empty()) return refuse(err);
  const auto report = stability_of(candidate);
  if (auto why = instability_reason(candidate, report); !why.empty()) return refuse(why);
  ChangeDecision d;
  d.accepted = true;
  d.params = candidate.controller;
  d.summary =
      fmt::format("kp={} kd={} mu={} ({}){}", gains.kp, gains.kd, gains.mu, source,
                  report.margins.phase_margin_deg
                      ? fmt::format(", phase margin {:.1f} deg", *report.margins.phase_margin_deg)
                      : "");
  return d;
}

ShaperDecision evaluate_shaper_change(const JointSetup& setup, const ShaperRequest& request) {
  ShaperDecision d;
  std::optional<config::ShaperType> type;
  std::string known;
  for (const auto t : {config::ShaperType::kNone, config::ShaperType::kZv, config::ShaperType::kZvd,
                       config::ShaperType::kZvdd, config::ShaperType::kEi, config::ShaperType::kEi2,
                       config::ShaperType::kEi3, config::ShaperType::kMzv}) {
    known += fmt::format("{}{}", known.empty() ? "" : ", ", config::to_string(t));
    if (config::to_string(t) == request.type) type = t;
  }
  if (!type) {
    d.reason = fmt::format("unknown shaper type '{}' (known: {})", request.type, known);
    return d;
  }
  if (*type == config::ShaperType::kNone) {
    d.accepted = true;
    d.summary = "none (pass-through)";
    return d;
  }
  if (!request.automatic) {
    if (!(std::isfinite(request.omega_rad_s) && request.omega_rad_s > 0.0)) {
      d.reason =
          fmt::format("omega must be a finite number > 0 rad/s, got {}", request.omega_rad_s);
      return d;
    }
    if (!(std::isfinite(request.zeta) && request.zeta >= 0.0 && request.zeta < 1.0)) {
      d.reason = fmt::format("zeta must be in [0, 1), got {}", request.zeta);
      return d;
    }
  }
  try {
    const auto t = shaping_type(*type);
    d.shaper =
        request.automatic
            ? analysis::design_shaper_for_loop(setup.design_plant, setup.controller.gains, t,
                                               setup.shaper_tolerance)
            : shaping::design_shaper(t, request.omega_rad_s, request.zeta, setup.shaper_tolerance);
  } catch (const std::exception& e) {
    d.reason =
        fmt::format("shaper {}{}: {}", request.type, request.automatic ? " auto" : "", e.what());
    return d;
  }
  d.accepted = true;
  d.summary = fmt::format("{} on w={:.4f} rad/s zeta={:.4f}{}", request.type, d.shaper->omega_rad_s,
                          d.shaper->zeta,
                          request.automatic ? " (auto: the closed loop's dominant mode)" : "");
  return d;
}

FeedForwardDecision evaluate_feedforward_change(const JointSetup& setup, const std::string& mode) {
  FeedForwardDecision d;
  const auto& entry = config::param("controller.feedforward");
  std::string known;
  for (const auto& c : entry.choices)
    known += fmt::format("{}{}", known.empty() ? "" : ", ", c.name);
  const auto m = controller::parse_feedforward_mode(mode);
  if (!m) {
    d.reason = fmt::format("unknown feed-forward mode '{}' (known: {})", mode, known);
    return d;
  }
  const auto& ff = setup.feedforward;
  d.accepted = true;
  d.mode = *m;
  d.summary = *m == controller::FeedForwardMode::kNone
                  ? fmt::format("none (ramped out over {} ticks)", ff.ramp_ticks)
                  : fmt::format("{} (1/Kv={:.6g}{}, ramped over {} ticks)", mode, ff.velocity_gain,
                                *m == controller::FeedForwardMode::kAcceleration
                                    ? fmt::format(" acc={:.6g}", ff.acceleration_gain)
                                    : std::string(),
                                ff.ramp_ticks);
  return d;
}

LoadDecision evaluate_load_change(double force_n, double payload_kg, double bit_mass_kg) {
  LoadDecision d;
  const auto& entry = config::param("plant.load.force_n");
  if (!std::isfinite(force_n)) {
    d.reason = fmt::format("force_n must be a finite number, got {}", force_n);
    return d;
  }
  if (!entry.range.contains(force_n)) {
    d.reason = fmt::format("force_n must be {} N, got {}", entry.range.describe(), force_n);
    return d;
  }
  if (!std::isnan(payload_kg)) {
    const auto& mass = config::param("plant.load.payload_mass_kg");
    if (!(std::isfinite(payload_kg) && mass.range.contains(payload_kg))) {
      d.reason =
          fmt::format("payload_mass_kg must be {} kg, got {}", mass.range.describe(), payload_kg);
      return d;
    }
    d.payload_kg = payload_kg;
  }
  if (!std::isnan(bit_mass_kg)) {
    const auto& mass = config::param("gravity.bit_mass_kg");
    if (!(std::isfinite(bit_mass_kg) && mass.range.contains(bit_mass_kg))) {
      d.reason =
          fmt::format("bit_mass_kg must be {} kg, got {}", mass.range.describe(), bit_mass_kg);
      return d;
    }
    d.bit_mass_kg = bit_mass_kg;
  }
  d.accepted = true;
  d.force_n = force_n;
  d.summary = fmt::format("force {} N", force_n);
  if (d.payload_kg) d.summary += fmt::format(", payload {} kg", *d.payload_kg);
  if (d.bit_mass_kg) d.summary += fmt::format(", bit mass {} kg", *d.bit_mass_kg);
  return d;
}

}  // namespace bolter::services
