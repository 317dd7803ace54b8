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
//                approx = oustaloup | refined | gl (fractional laws, default oustaloup),
//                order (Oustaloup order N, integer >= 1, default 5),
//                wb, wh (Oustaloup band, rad/s, 0 < wb < wh; default 1e-2 .. 1e4),
//                memory (Gruenwald-Letnikov memory length in samples, integer >= 1),
//                umin, umax (output limits, umin < umax; default unlimited)
//   shaper     : "TYPE:w=RAD_S,zeta=Z[,v=TOL]" TYPE in zv | zvd | zvdd | ei | ei2 | ei3 | mzv,
//                w > 0, zeta in [0, 1), v = EI residual tolerance in (0, 1) (default 0.05);
//                or "auto:TYPE[,v=TOL]": design TYPE on the dominant oscillatory mode
//                identified from the closed loop it will shape.
//   plant      : "paper" | "table1" | a YAML file holding either
//                  velocity_gain, omega_h, zeta_h         (Kv, wh, zeta of eq. 1)
//                or k, a2, a1                          (eq. 1's printed coefficients
//                                                       K / (s (a2 s^2 + a1 s + 1)))
//                and optionally gain_scale (multiplies Kv; default 1).
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "bolter/controller/gains.hpp"
#include "bolter/plant/linear_plant.hpp"

namespace bolter::analyze {

class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FractionalApprox { kOustaloup, kRefinedOustaloup, kGrunwaldLetnikov };

// How the sampled loop realizes the controller in discrete time (ignored by continuous analyses).
struct DiscreteOptions {
  FractionalApprox approx = FractionalApprox::kOustaloup;
  int order = 5;
  double omega_low = 1e-2;
  double omega_high = 1e4;
  int gl_memory = 2000;
  std::optional<double> u_min;
  std::optional<double> u_max;
};

struct ControllerSpec {
  controller::ControllerGains gains;
  DiscreteOptions discrete;
  std::string text;  // the spec as given, for reports
};

enum class ShaperType { kZv, kZvd, kZvdd, kEi, kEi2, kEi3, kMzv };

struct ShaperSpec {
  ShaperType type = ShaperType::kZvd;
  bool automatic = false;  // "auto:TYPE": w and zeta come from the identified closed-loop mode
  double omega = 0.0;      // rad/s
  double zeta = 0.0;
  double tolerance = 0.05;  // EI family residual vibration tolerance
  std::string text;
};

struct PlantSpec {
  plant::LinearPlant plant;
  std::string name;  // "paper", "table1" or the file path
};

ControllerSpec parse_controller_spec(std::string_view text);
ShaperSpec parse_shaper_spec(std::string_view text);
// Presets come from common/plant; a file is read as YAML (see above).
PlantSpec parse_plant_spec(std::string_view text);

// Parses a whole string as a finite double; throws SpecError naming `what` otherwise.
double parse_finite_double(std::string_view value, std::string_view what);

std::string_view to_string(ShaperType type);
std::string_view to_string(controller::ControllerType type);
ShaperType parse_shaper_type(std::string_view name);  // throws SpecError

// Checks a physical plant: finite, Kv > 0, wh > 0, zeta_h > 0 (throws SpecError naming `where`).
void validate_plant(const plant::LinearPlant& p, std::string_view where);

}  // namespace bolter::analyze
