#pragma once
// Closed-loop stability of 1 + C(s) G(s) = 0 from the exact (fractional) characteristic function.
//
// - count: the argument principle on Q (loop.hpp) along the boundary of the right half plane
//   {Re s >= 0, eps < |s| < R}: the imaginary axis (indented around s = 0) closed by a large
//   semicircle, R from FractionalPolynomial::root_radius_bound(). The branch cut of s^mu lies on
//   the negative real axis, outside this contour, so the count is the number of closed-loop poles
//   with |arg s| <= pi/2 on the principal sheet. The same count with 1 + L (which has the pole
//   of G at 0 excluded by the indentation) gives the same number (tested).
// - roots: Newton iteration on Q from the local minima of |Q| on a polar grid over the cut plane,
//   completed until the number found matches the argument-principle count of the whole sheet.
// - margins: all gain crossovers |L(jw)| = 1 and phase crossovers (L(jw) real negative) by
//   bracketing on a log grid plus Brent.
#include <optional>
#include <string>
#include <vector>

#include "bolter/analysis/loop.hpp"

namespace bolter::analysis {

struct MarginOptions {
  double omega_min_rad_s = 0.0;     // 0: automatic (1e-4 * min(wh, crossover estimate))
  double omega_max_rad_s = 0.0;     // 0: automatic (1e4 * wh)
  std::size_t grid_points = 16000;  // log grid; brackets crossovers, then Brent
};

struct Margins {
  // Every gain crossover, increasing, with its phase margin 180 + arg L wrapped to (-180, 180].
  std::vector<double> gain_crossovers_rad_s;
  std::vector<double> phase_margins_deg;
  // The one that matters: the crossover with the smallest phase margin.
  std::optional<double> gain_crossover_rad_s;
  std::optional<double> phase_margin_deg;
  // Every phase crossover (L(jw) on the negative real axis), with -20 log10 |L| there.
  std::vector<double> phase_crossovers_rad_s;
  std::vector<double> gain_margins_db;
  // The one that matters: the smallest |gain margin| (the least gain change, up or down, that
  // puts a point of the Nyquist curve on -1). Empty if the phase never crosses -180 deg.
  std::optional<double> phase_crossover_rad_s;
  std::optional<double> gain_margin_db;
};

Margins stability_margins(const LinearPlant& plant, const ControllerGains& gains,
                          const MarginOptions& options = {});

// Argument principle result for one closed contour.
struct ZeroCount {
  int zeros = 0;                 // winding number of f along the contour
  bool zero_on_contour = false;  // |f| fell below tolerance on the contour (marginal)
  double min_abs_on_contour = 0.0;
};

// Zeros of Q with Re s > 0 (principal sheet), contour as described above.
ZeroCount count_rhp_zeros(const FractionalPolynomial& q, double indentation_radius = 0.0);
// Zeros of Q on the whole principal sheet (keyhole contour around the cut; a full circle when
// all orders are integer).
ZeroCount count_principal_sheet_zeros(const FractionalPolynomial& q);
// Zeros of 1 + L(s) in the RHP counted directly from the open loop (independent of Q).
ZeroCount count_rhp_zeros_open_loop(const LinearPlant& plant, const ControllerGains& gains);

// Zeros of Q on the principal sheet (|arg s| < pi), sorted by decreasing real part.
std::vector<Complex> find_roots(const FractionalPolynomial& q);

struct StabilityReport {
  bool stable = false;
  bool marginal = false;               // a root on (or numerically at) the imaginary axis
  int rhp_root_count = 0;              // argument principle
  std::vector<Complex> rhp_roots;      // located, Re >= 0, Im >= 0 listed as well as Im < 0
  std::vector<Complex> roots;          // every principal-sheet root found, by decreasing real part
  int principal_sheet_root_count = 0;  // argument principle on the keyhole
  std::optional<Complex> dominant_root;  // the rightmost root (Im >= 0 of a pair)
  Margins margins;
  std::string note;  // e.g. why a root list may be incomplete
};

StabilityReport analyze_stability(const LinearPlant& plant, const ControllerGains& gains,
                                  const MarginOptions& margin_options = {});

}  // namespace bolter::analysis
