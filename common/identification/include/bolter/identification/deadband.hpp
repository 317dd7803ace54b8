#pragma once
// The valve's dead band (spool overlap) bracketed from a record of valve commands u_k and rod
// positions y_k (identify.hpp's Record and sample convention), by where motion starts and where
// it does not (README.md, "Dead band"):
//   rest window ending at k: the position's range over the last H samples is at most
//     delta = v_rest H Ts (average speed at most v_rest);
//   lower bracket: the largest |u| held with one sign over the 2H commands before a rest window
//     ending at k (the valve saw at least that for 2H samples and the joint did not move), less
//     the opening that would move the joint at 2 v_rest at the estimated gain: 2 v_rest / Kv;
//   upper bracket: the smallest command in the motion's direction, maximised over the 3H commands
//     before an onset (a rest window [k-2H, k-H] followed by a displacement of more than delta
//     over [k-H, k]): some command at least the dead band must have opened the valve, and a
//     spool that follows its command without overshoot never exceeds the largest recent one.
// The value reported is the middle of the bracket. Without an onset the upper bracket is
// unknown (upper = infinity); without a rest window under command the lower one is 0.
#include <cstddef>
#include <string>

#include "bolter/identification/identify.hpp"

namespace bolter::identification {

struct DeadbandOptions {
  double rest_speed_m_s = 1e-5;  // v_rest: slower than this over a window counts as at rest
  double window_s = 0.2;         // H Ts: longer than the spool's and the hydraulic mode's lags
  double velocity_gain = 0.0;    // Kv (position per command per s) for the lower bracket's
                                 // correction 2 v_rest / Kv; 0: no correction
};

struct DeadbandEstimate {
  bool determined = false;  // both brackets found (an onset and a rest window under command)
  std::string message;
  double value = 0.0;  // (lower + upper) / 2, in the record's command unit
  double lower = 0.0;
  double upper = 0.0;            // infinity without an onset
  std::size_t rest_windows = 0;  // rest windows under a non-zero command of one sign
  std::size_t onsets = 0;        // onsets of motion explained by a command in their direction
};

// Throws std::invalid_argument for a malformed record (as identify_linear) or bad options
// (non-finite or non-positive speed or window, a window shorter than one sample, a record
// shorter than three windows).
DeadbandEstimate estimate_deadband(const Record& record, const DeadbandOptions& options = {});

// "dead band  0.0503  [0.0497, 0.0509]  (12 onsets, 340 rest windows)" or why not.
std::string format_deadband(const DeadbandEstimate& e);

}  // namespace bolter::identification
