#pragma once
// The named plant presets, taken from common/plant.
#include "bolter/plant/linear_plant.hpp"

namespace bolter::analyze {

plant::LinearPlant paper_plant();
plant::LinearPlant table1_plant();

}  // namespace bolter::analyze
