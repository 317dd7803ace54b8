#pragma once
// Parsers for bolter-analyze's command-line specs. Every parser either returns a fully validated
// value or throws SpecError with a message that names the spec, the key and what is wrong, so
// the CLI can print it and exit non-zero.
//
// The keys stand for parameter-file entries of common/config's schema, whose names, ranges and
// defaults they use (common/config/PARAMETERS.md):
//
//   controller : "TYPE:key=value,..."   TYPE a controller.type (pd | pid | fopd | fopid)
//       gains  : kp, kd, ki, mu, lambda = controller.gains.*, tf = derivative_filter_s; the
//                gains the law has, required unless the schema has a default (tf: 0)
//       discrete realization (used by the sampled loop only; fractional laws):
//                approx = controller.approximation.method (refined = refined_oustaloup),
//                order, wb = band_low_rad_s, wh = band_high_rad_s (wb < wh; the pi/Ts bound
//                is the sampled loop's), memory = gl_memory;
//                umin, umax = controller.output_limits (umin < umax; default unlimited)
//                (unset: common/controller's ControllerParams defaults)
//   shaper     : "TYPE:w=RAD_S,zeta=Z[,v=TOL]" TYPE a shaper.type other than none,
//                w, zeta = shaper.design.{omega_rad_s, zeta}, v = shaper.tolerance;
//                or "auto:TYPE[,v=TOL]": design TYPE on the dominant oscillatory mode
//                identified from the closed loop it will shape.
//   plant      : "paper" | "table1" | a YAML plant file (common/plant's schema: a `linear`,
//                `coefficients` or `cylinder` section; see common/plant/presets/).
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "bolter/controller/gains.hpp"
#include "bolter/fractional/fractional_operator.hpp"
#include "bolter/plant/linear_plant.hpp"
#include "bolter/shaping/shaper.hpp"

namespace bolter::analyze {

class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How the sampled loop realizes the controller in discrete time (ignored by continuous analyses).
// Unset fields keep common/controller's defaults (ControllerParams / FractionalApproximation).
struct DiscreteOptions {
  std::optional<fractional::Method> approx;
  std::optional<int> order;
  std::optional<double> omega_low;
  std::optional<double> omega_high;
  std::optional<int> gl_memory;
  std::optional<double> u_min;
  std::optional<double> u_max;
};

struct ControllerSpec {
  controller::ControllerGains gains;
  DiscreteOptions discrete;
  std::string text;  // the spec as given, for reports
};

using shaping::ShaperType;

struct ShaperSpec {
  ShaperType type = ShaperType::kZvd;
  bool automatic = false;  // "auto:TYPE": w and zeta come from the identified closed-loop mode
  double omega = 0.0;      // rad/s
  double zeta = 0.0;
  double tolerance = shaping::kDefaultEiTolerance;  // EI family residual vibration tolerance
  std::string text;
};

struct PlantSpec {
  plant::LinearPlant plant;
  std::string name;  // "paper", "table1" or the file path
};

ControllerSpec parse_controller_spec(std::string_view text);
ShaperSpec parse_shaper_spec(std::string_view text);
// Presets and files through common/plant (plant_from_spec); errors become SpecError.
PlantSpec parse_plant_spec(std::string_view text);

// Checks a command-line value against the parameter-file entry at `path` (common/config's schema,
// e.g. "shaper.design.zeta"); throws SpecError naming `what`, the range and the entry. A Nyquist
// bound is not checked (no sample time is known here). Returns v.
double check_param(std::string_view path, double v, std::string_view what);

// Parses a whole string as a finite double; throws SpecError naming `what` otherwise.
double parse_finite_double(std::string_view value, std::string_view what);

std::string_view to_string(controller::ControllerType type);
// Only the short names (zv zvd zvdd ei ei2 ei3 mzv); throws SpecError.
ShaperType parse_shaper_type(std::string_view name);

// Checks a physical plant: finite, Kv > 0, wh > 0, zeta_h > 0 (throws SpecError naming `where`).
void validate_plant(const plant::LinearPlant& p, std::string_view where);

}  // namespace bolter::analyze
