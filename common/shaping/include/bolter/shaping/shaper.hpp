#pragma once
// Input shapers designed from one vibration mode (omega, zeta): a shaper is a train of impulses
// I(s) = sum_i A_i exp(-s t_i) convolved with the reference. All designs here have positive
// amplitudes with sum A_i = 1 (unit DC gain) and t_1 = 0.
//
// Residual vibration (Singhose's percentage vibration, as a ratio): for a mode of natural
// frequency w and damping z, with q = z w + j w sqrt(1 - z^2),
//   V(w, z) = | sum_i A_i exp(q (t_i - t_N)) |,
// the amplitude of the vibration left after the last impulse t_N, relative to the vibration a
// single unit impulse at t_N would leave. V = 0 means the shaper cancels that mode exactly.
//
// Designs (T_d = 2 pi / (w sqrt(1 - z^2)), K = exp(-z pi / sqrt(1 - z^2))):
//   ZV    [1, K] / (1 + K)                     at 0, T_d/2
//   ZVD   [1, 2K, K^2] / (1 + K)^2             at 0, T_d/2, T_d
//   ZVDD  [1, 3K, 3K^2, K^3] / (1 + K)^3       at 0, T_d/2, T_d, 3T_d/2
//   MZV   [1, sqrt2 K', K'^2] / (1 + sqrt2 K' + K'^2), K' = K^(3/4), at 0, 3T_d/8, 3T_d/4
//   EI, two-hump EI, three-hump EI: solved numerically from their constraints (see
//   common/analysis/README.md); with zeta = 0 they reduce to Singhose's closed forms.
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace bolter::shaping {

enum class ShaperType { kZv, kZvd, kZvdd, kMzv, kEi, kEi2Hump, kEi3Hump };

// "zv", "zvd", "zvdd", "mzv", "ei", "ei2", "ei3" (also "2hei"/"ei-2hump", "3hei"/"ei-3hump").
std::string_view to_string(ShaperType type);
// Throws std::invalid_argument naming the unknown name.
ShaperType parse_shaper_type(std::string_view name);

struct Impulse {
  double time_s = 0.0;
  double amplitude = 0.0;
};

struct Shaper {
  ShaperType type = ShaperType::kZvd;
  double omega_rad_s = 0.0;  // design natural frequency
  double zeta = 0.0;         // design damping ratio
  double tolerance = 0.0;    // EI family: allowed vibration V at the humps; 0 for ZV family
  std::vector<Impulse> impulses;

  double duration_s() const { return impulses.empty() ? 0.0 : impulses.back().time_s; }
  double dc_gain() const;
};

inline constexpr double kDefaultEiTolerance = 0.05;

// Designs a shaper for the mode (omega_rad_s, zeta). Throws std::invalid_argument for
// omega <= 0 or not finite, zeta outside [0, 1), tolerance outside (0, 0.3) (EI family), and
// std::runtime_error when a numerical EI design does not converge (named in the message).
Shaper design_shaper(ShaperType type, double omega_rad_s, double zeta,
                     double tolerance = kDefaultEiTolerance);

// V(w, z) of an impulse train (definition above). Impulses must be sorted by time.
double residual_vibration(std::span<const Impulse> impulses, double omega_rad_s, double zeta);

// V at w = frequency_ratio * (design omega), with the design damping.
double residual_vibration(const Shaper& shaper, double frequency_ratio);

struct SensitivityPoint {
  double frequency_ratio = 0.0;  // w_actual / w_design
  double residual = 0.0;         // V
};

// V against frequency error over [ratio_lo, ratio_hi] with n >= 2 evenly spaced points.
std::vector<SensitivityPoint> sensitivity_curve(const Shaper& shaper, double ratio_lo,
                                                double ratio_hi, std::size_t n);

// Width (in frequency ratio) of the contiguous band around ratio 1 where V <= level; the usual
// "insensitivity" figure (e.g. level 0.05). Returns 0 when V(1) > level.
double insensitivity(const Shaper& shaper, double level);

}  // namespace bolter::shaping
