#include "plant_presets.hpp"

namespace bolter::analyze {

// Eq. 1 exactly as printed: 45.1 / (s (s^2/436.81 + 0.04 s + 1)).
plant::LinearPlant paper_plant() {
  return plant::LinearPlant::from_coefficients(45.1, 1.0 / 436.81, 0.04);
}
plant::LinearPlant table1_plant() { return paper_plant(); }  // TODO(plant lib)

}  // namespace bolter::analyze
