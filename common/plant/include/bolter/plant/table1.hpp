#pragma once
// Table 1 of the paper (the roof-bolter's hydraulic cylinder), converted to SI: the one place
// these numbers are written. The physical-parameter descriptors (plant_fields.hpp), the plant
// presets, the nonlinear cylinder's defaults and the parameter-file schema (common/config) read
// them from here.
namespace bolter::plant::table1 {

inline constexpr double kStrokeM = 1.100;                   // L = 1100 mm
inline constexpr double kBoreM = 0.080;                     // D = 80 mm, cylinder bore
inline constexpr double kRodM = 0.045;                      // d = 45 mm, piston rod diameter
inline constexpr double kLoadMassKg = 2000.0;               // m_t, drive equivalent load
inline constexpr double kBulkModulusPa = 7.0e8;             // beta_e, oil effective bulk modulus
inline constexpr double kDampingRatio = 0.4;                // xi_h, hydraulic damping ratio
inline constexpr double kValveAreaGradientM = 0.018;        // c_w = 18 mm (m^2 per m of stroke)
inline constexpr double kValveRatedPressureDropPa = 1.6e6;  // Delta p = 1.6 MPa
inline constexpr double kOilDensityKgM3 = 860.0;            // rho

}  // namespace bolter::plant::table1
