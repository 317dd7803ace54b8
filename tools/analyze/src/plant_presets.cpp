#include "plant_presets.hpp"

#include "bolter/plant/hydraulic_params.hpp"

namespace bolter::analyze {

plant::LinearPlant paper_plant() { return plant::paper_plant(); }
plant::LinearPlant table1_plant() { return plant::table1_plant(); }

}  // namespace bolter::analyze
