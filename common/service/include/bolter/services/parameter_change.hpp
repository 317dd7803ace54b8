#pragma once
// A change of a running joint controller's law (bolter/parameter_change, idl/bolter.idl), judged
// before it takes effect: the candidate gains (given, or from the section 3 tuner on the joint's
// design model), validated as a parameter file's are, and the exact stability analysis of the
// candidate closed loop on that model. No DDS: the controller service only adapts the message,
// hands the prepared law to its loop thread and publishes the answer.
#include <limits>
#include <optional>
#include <string>

#include "bolter/controller/controller_params.hpp"
#include "bolter/controller/feed_forward.hpp"
#include "bolter/services/joint_setup.hpp"

namespace bolter::services {

enum class ChangeKind { kSetGains, kTune };

struct ChangeRequest {
  ChangeKind kind = ChangeKind::kSetGains;
  // kSetGains: the new values; nullopt keeps the value in effect.
  std::optional<double> kp, kd, mu;
  // kTune: the section 3 spec.
  double wcg_rad_s = 0.0;
  double phase_margin_deg = 0.0;
};

struct ChangeDecision {
  bool accepted = false;
  std::string reason;                   // refused: the field, the tuner's or the instability
  controller::ControllerParams params;  // accepted: the law to run (setup's, new gains)
  std::string summary;                  // accepted: "kp=.. kd=.. mu=.. (source), phase margin .."
};

// Judges `request` against the law in effect (`current`: its design plant and controller).
// Refusals name the problem: a non-finite value, a parameter out of its range, a tuning spec the
// tuner rejects, or the candidate loop's instability (instability_reason's text).
ChangeDecision evaluate_change(const JointSetup& current, const ChangeRequest& request);

// CHANGE_SHAPER: the shaper service's. A type of the parameter file ("none", "zv", "zvd", ...);
// "none" is pass-through; otherwise designed on the mode given or, automatic, on the dominant
// oscillatory mode of the joint's continuous closed loop with the parameter file's gains
// (analysis::design_shaper_for_loop), with the file's EI tolerance.
struct ShaperRequest {
  std::string type;
  bool automatic = false;
  double omega_rad_s = 0.0;
  double zeta = 0.0;
};

struct ShaperDecision {
  bool accepted = false;
  std::string reason;                     // refused: why
  std::optional<shaping::Shaper> shaper;  // accepted: nullopt = pass-through
  std::string summary;                    // accepted: "zvd on w=.. rad/s zeta=.." / "none"
};

ShaperDecision evaluate_shaper_change(const JointSetup& setup, const ShaperRequest& request);

// CHANGE_FEEDFORWARD: the controller's. A mode of the schema's controller.feedforward ("none",
// "velocity", "acceleration"); the gains are the joint's (JointSetup::feedforward, from its
// design model), so the closed loop's poles and its stability do not change (feed_forward.hpp).
struct FeedForwardDecision {
  bool accepted = false;
  std::string reason;  // refused: the unknown mode and the known ones
  controller::FeedForwardMode mode = controller::FeedForwardMode::kNone;
  std::string summary;  // accepted: "velocity (1/Kv=.., ramp .. ticks)"
};
FeedForwardDecision evaluate_feedforward_change(const JointSetup& setup, const std::string& mode);

// CHANGE_LOAD: the plant emulator's. The constant force (N, extending positive) from the change's
// tick on, replacing the parameter file's force and step, and optionally the payload (kg, NaN:
// keep), replacing the file's; checked against the schema's plant.load.force_n and
// plant.load.payload_mass_kg ranges.
struct LoadDecision {
  bool accepted = false;
  std::string reason;  // refused: non-finite or out of range
  double force_n = 0.0;
  std::optional<double> payload_kg;   // nullopt: keep the payload in effect
  std::optional<double> bit_mass_kg;  // nullopt: keep the mass at the bit in effect
  // accepted: "force -5000 N" [", payload 300 kg"] [", bit mass 50 kg"]
  std::string summary;
};
LoadDecision evaluate_load_change(double force_n,
                                  double payload_kg = std::numeric_limits<double>::quiet_NaN(),
                                  double bit_mass_kg = std::numeric_limits<double>::quiet_NaN());

}  // namespace bolter::services
