#pragma once
// Parsers for bolter-analyze's command-line specs. Every parser either returns a fully validated
// value or throws SpecError with a message that names the spec, the key and what is wrong, so
// the CLI can print it and exit non-zero.
//
//   controller : "TYPE:key=value,..."   TYPE in pd | pid | fopd | fopid
//       gains  : kp (required, > 0), kd (required, >= 0), ki (pid/fopid, required, >= 0),
//                mu (fopd/fopid, required, in (0, 2)), lambda (fopid, required, in (0, 2)),
//                tf (pd/pid derivative filter time constant, s, >= 0, default 0)
//       discrete realization (used by the sampled loop only):
//                approx = oustaloup | refined | gl (fractional laws),
//                order (Oustaloup order N, integer in [1, 16]: fractional::kMaxOustaloupOrder),
//                wb, wh (Oustaloup band, rad/s, 0 < wb < wh),
//                memory (Gruenwald-Letnikov memory length in samples, integer >= 1),
//                umin, umax (output limits, umin < umax; default unlimited)
//                (defaults: those of common/controller's ControllerParams)
//   shaper     : "TYPE:w=RAD_S,zeta=Z[,v=TOL]" TYPE in zv | zvd | zvdd | ei | ei2 | ei3 | mzv,
//                w > 0, zeta in [0, 1), v = EI residual tolerance in (0, 0.3) (default 0.05);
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

// Parses a whole string as a finite double; throws SpecError naming `what` otherwise.
double parse_finite_double(std::string_view value, std::string_view what);

std::string_view to_string(controller::ControllerType type);
// Only the short names (zv zvd zvdd ei ei2 ei3 mzv); throws SpecError.
ShaperType parse_shaper_type(std::string_view name);

// Checks a physical plant: finite, Kv > 0, wh > 0, zeta_h > 0 (throws SpecError naming `where`).
void validate_plant(const plant::LinearPlant& p, std::string_view where);

}  // namespace bolter::analyze
