#pragma once
// The paper's load claim judged on the load-robustness grid (load_robustness.hpp): the composite
// controller (FO-PD^mu tuned by section 3 plus a ZVD) keeps the joint fast, stable and precise
// while the load changes, and the flat phase makes the overshoot insensitive to the plant gain.
//
// The figures are taken from the grid (summarize_load_claim) and judged against stated
// thresholds (judge_load_claim), so the verdict follows the numbers and can be tested on
// synthetic figures. "Composite" = FO-PD with ZVD, over every plant, payload, gain and
// feed-forward setting of the grid.
//
//   stable       every composite case finite and settled (2 % band) within its record
//   fast         the composite's slowest 2 % settling time <= settling_ratio x its nominal one
//                (eq. 1, payload x1, gain x1, no feed-forward)
//   precise      the composite's largest |final positioning error| and its largest |error under
//                the constant force| <= band_fraction x the move (the settling band: an error
//                beyond it is a move that never settles)
//   insensitive  the composite's overshoot spread over the gains (max - min at the nominal
//                payload, worst plant, no feed-forward) <= max(spread_floor_pts,
//                spread_ratio x the PD-with-ZVD's): either invisible against the 2-point band or
//                clearly smaller than the integer law's
//   flat phase   without a shaper, FO-PD's spread < spread_ratio x PD's (the flat phase, not the
//                shaper, is what makes the difference) or both <= spread_floor_pts
// Verdict: "holds" when all five hold; "does not hold" when stable or insensitive fails;
// otherwise "holds in part" (why names the parts that fail).
#include <string>

#include "bolter/simulation/load_robustness.hpp"

namespace bolter::simulation {

// The spread (max - min, percentage points) of the overshoot over the grid's gain scales for one
// law, shaper and feed-forward setting at one payload, the larger over the grid's plants.
// Throws std::out_of_range when the grid lacks a case.
double overshoot_spread(const LoadGrid& g, Law law, bool zvd, bool feedforward,
                        double payload_scale);

struct LoadClaimFigures {
  double composite_spread_pts = 0.0;  // FO-PD + ZVD, no feed-forward, payload x1
  double pd_zvd_spread_pts = 0.0;     // PD + ZVD, the same
  double fopd_spread_pts = 0.0;       // FO-PD without a shaper
  double pd_spread_pts = 0.0;         // PD without a shaper
  bool composite_all_settled = false;
  double composite_nominal_settling_s = 0.0;
  double composite_worst_settling_s = 0.0;
  double composite_worst_final_error_m = 0.0;  // |.|
  double composite_worst_load_error_m = 0.0;   // |.|, FO-PD under the constant force
  double pd_worst_load_error_m = 0.0;          // |.|
  double integral_worst_load_error_m = 0.0;    // |.|, FO-PI^lambda D^mu; NaN if not in the grid
  double move_m = 0.0;
};

struct LoadClaimThresholds {
  double spread_floor_pts = 0.5;  // a quarter of the 2 % settling band
  double spread_ratio = 0.5;      // as the report's gain-robustness claim (section 3)
  double settling_ratio = 1.25;
  double band_fraction = 0.02;  // the settling band
};

struct LoadClaimVerdict {
  bool stable = false;
  bool fast = false;
  bool precise = false;
  bool insensitive = false;
  bool flat_phase = false;
  std::string verdict;  // holds | holds in part | does not hold
  std::string why;      // each part, with its figures and threshold
};

// Needs PD and FO-PD, with and without ZVD, without feed-forward, payload x1 and eq. 1 at gain
// x1 in the grid (std::out_of_range otherwise).
LoadClaimFigures summarize_load_claim(const LoadGrid& g);

LoadClaimVerdict judge_load_claim(const LoadClaimFigures& f, const LoadClaimThresholds& t = {});

}  // namespace bolter::simulation
