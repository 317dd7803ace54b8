#include "bolter/services/parameter_change.hpp"

#include <fmt/format.h>

#include <cmath>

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
    auto tuned =
        tuned_gains(current.design_plant, gains.type, request.wcg_rad_s, request.phase_margin_deg);
    if (!tuned.gains) return refuse(tuned.error);
    // The tuner gives the law's gains; the filter and the other terms stay the joint's.
    gains.kp = tuned.gains->kp;
    gains.kd = tuned.gains->kd;
    gains.mu = tuned.gains->mu;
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

}  // namespace bolter::services
