// Section 0 of the paper report: eq. 1, its arithmetic, and Table 1 behind it.
#include "report_parts.hpp"

namespace bolter::analyze::paper_report {

void model_section(Report& rep) {
  auto& claims = rep.claims;
  auto& md = rep.md;
  const LinearPlant& plant = rep.plant;
  const LinearPlant& t1 = rep.t1;
  // ---------------------------------------------------------------- 0. Model
  md << "## 0. The model, eq. 1\n\n"
     << "The `paper` preset is eq. 1 exactly as printed: G(s) = 45.1 / (s (s²/436.81 + 0.04 s + "
        "1)).\n\n"
     << "| preset | K_v (m/s per unit input) | ω_h (rad/s) | ζ_h |\n|---|---|---|---|\n"
     << fmt::format("| paper | {} | {} | {} |\n", num(plant.velocity_gain, 6),
                    num(plant.omega_h, 6), num(plant.zeta_h, 6))
     << fmt::format("| table1 | {} | {} | {} |\n\n", num(t1.velocity_gain, 6), num(t1.omega_h, 6),
                    num(t1.zeta_h, 6));
  {
    const double kv = paper::kKq / paper::kAp;
    claims.push_back({"E1a", "k_q/A_p = 0.155/(3434e-6) = 45.1", num(kv, 5),
                      std::fabs(kv - paper::kGain) < 0.05 ? "holds" : "does not hold",
                      "arithmetic of eq. 1"});
    const double wh2 = paper::kOmegaH * paper::kOmegaH;
    claims.push_back({"E1b", "ω_h² = 20.9² = 436.81", num(wh2, 6),
                      std::fabs(wh2 - paper::kA2) < 1e-9 * paper::kA2 ? "holds" : "does not hold",
                      "arithmetic of eq. 1"});
    const double a1 = 2.0 * paper::kXiH / paper::kOmegaH;
    const double zeta_implied = paper::kA1 * paper::kOmegaH / 2.0;
    claims.push_back(
        {"E1c", "2 ξ_h/ω_h = 2·0.4/20.9 = 0.04",
         fmt::format("2·0.4/20.9 = {}; the printed 0.04 means ζ_h = {}", num(a1, 4),
                     num(zeta_implied, 4)),
         std::fabs(a1 - paper::kA1) < 5e-4 ? "holds" : "does not hold",
         "eq. 1 rounds 0.0383 to 0.04; the `paper` preset keeps the printed 0.04 (ζ_h = 0.418)"});
  }

  {
    // Eq. 1 against Table 1 (common/plant's derivation; its assumptions are in its README).
    const auto d = plant::derive_linear(plant::table1_params());
    claims.push_back(
        {"E1d", "A_p = 3434e-6 m² for Table 1's D = 80 mm, d = 45 mm",
         fmt::format("annulus π(D²−d²)/4 = {} m²", num(d.piston_area_m2, 5)),
         std::fabs(d.piston_area_m2 - paper::kAp) < 5e-3 * paper::kAp ? "holds" : "does not hold",
         "A_p is the rod-side annulus"});
    // V_t that would give eq. 1's omega_h with Table 1's beta_e, A_p, m_t.
    const auto t1p = plant::table1_params();
    const double vt_needed = 4.0 * t1p.bulk_modulus_pa * d.piston_area_m2 * d.piston_area_m2 /
                             (paper::kOmegaH * paper::kOmegaH * t1p.mass_kg);
    claims.push_back(
        {"E1e", "ω_h = √(4 β_e A_p² / (V_t m_t)) = 20.9 rad/s with Table 1's parameters",
         fmt::format("{} rad/s with V_t = stroke × A_p = {} m³; 20.9 rad/s would need V_t = {} m³ "
                     "({}× stroke × A_p)",
                     num(d.omega_h_rad_s), num(d.total_volume_m3, 4), num(vt_needed, 4),
                     num(vt_needed / d.total_volume_m3, 3)),
         std::fabs(d.omega_h_rad_s - paper::kOmegaH) < 0.05 * paper::kOmegaH ? "holds"
                                                                             : "does not hold",
         std::fabs(vt_needed / d.total_volume_m3 - 10.0) < 0.2
             ? "Table 1 does not state V_t; the factor is 10 within 2 %, which looks like a "
               "decimal slip in V_t (or in β_e or m_t)"
             : "Table 1 does not state V_t; no volume consistent with the stroke gives 20.9 "
               "rad/s"});
    claims.push_back(
        {"E1f",
         fmt::format("k_q = 0.155 follows from Table 1's valve (c_w = {:g} mm, Δp = {:g} MPa, "
                     "ρ = {:g})",
                     plant::table1::kValveAreaGradientM * 1e3,
                     plant::table1::kValveRatedPressureDropPa / 1e6,
                     plant::table1::kOilDensityKgM3),
         fmt::format("orifice equation k_q = C_d w √(Δp/ρ) with C_d = {} gives {} m²/s (K_v = {} "
                     "1/s against eq. 1's 45.1)",
                     num(t1p.discharge_coefficient, 3), num(d.flow_gain_m2_s, 4),
                     num(d.velocity_gain_per_s, 4)),
         std::fabs(d.flow_gain_m2_s - paper::kKq) < 0.05 * paper::kKq ? "holds"
                                                                      : "cannot be reproduced",
         "the paper gives no derivation of k_q; C_d is an assumption"});
  }
}

}  // namespace bolter::analyze::paper_report
