#pragma once
// One discrete fractional operator D^alpha at a fixed sample time, realised by one of three
// methods; what a controller holds for its fractional terms.
//   kOustaloup / kRefinedOustaloup: design_oustaloup() -> SosFilter::tustin() (prewarp optional)
//   kGrunwaldLetnikov:             GrunwaldLetnikov with `gl_memory` samples
// alpha = 0 is the identity. step() neither allocates nor locks.
#include <complex>
#include <cstddef>
#include <string>

#include "bolter/fractional/grunwald_letnikov.hpp"
#include "bolter/fractional/oustaloup.hpp"
#include "bolter/fractional/sos_filter.hpp"

namespace bolter::fractional {

enum class Method { kOustaloup, kRefinedOustaloup, kGrunwaldLetnikov };

// "oustaloup", "refined", "gl" (also accepts "refined_oustaloup", "grunwald_letnikov").
Method parse_method(const std::string& name);  // throws std::invalid_argument
const char* method_name(Method m);

struct OperatorSpec {
  double alpha = 0.5;
  Method method = Method::kOustaloup;
  double omega_low = 0.1;      // Oustaloup band, rad/s
  double omega_high = 1000.0;  // must be below Nyquist pi/Ts
  int order = 5;               // Oustaloup N
  double prewarp_rad_s = 0.0;  // 0: plain Tustin
  double integer_pole_factor = 10.0;
  std::size_t gl_memory = 1000;  // samples
};

class FractionalOperator {
 public:
  FractionalOperator() = default;  // identity
  // Throws std::invalid_argument naming the offending field.
  FractionalOperator(const OperatorSpec& spec, double sample_time_s);

  double step(double x) noexcept {
    switch (kind_) {
      case Kind::kIdentity:
        return x;
      case Kind::kSos:
        return sos_.step(x);
      case Kind::kGl:
        return gl_.step(x);
    }
    return x;
  }
  void reset() noexcept;
  void set_steady_state(double x) noexcept;
  double steady_state_gain() const noexcept;
  std::complex<double> response(double omega) const;  // discrete H(e^{j omega Ts})

  const OperatorSpec& spec() const noexcept { return spec_; }
  const SosFilter& sos() const noexcept { return sos_; }

 private:
  enum class Kind { kIdentity, kSos, kGl };
  OperatorSpec spec_{};
  Kind kind_ = Kind::kIdentity;
  SosFilter sos_{};
  GrunwaldLetnikov gl_{};
};

}  // namespace bolter::fractional
