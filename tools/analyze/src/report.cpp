// `bolter-analyze paper`: sets each claim of the paper beside what the libraries compute for the
// paper's model, and writes DIR/report.md plus PNG figures. Every number in the report is
// computed here at run time; the paper's printed figures appear only as "the paper says".
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "bolter/analysis/frequency_response.hpp"
#include "bolter/analysis/mode.hpp"
#include "bolter/analysis/stability.hpp"
#include "bolter/analysis/step_response.hpp"
#include "bolter/analysis/tuning.hpp"
#include "bolter/plant/hydraulic_params.hpp"
#include "bolter/plant/table1.hpp"
#include "bolter/shaping/shaper.hpp"
#include "bolter/simulation/joint_loop.hpp"
#include "commands.hpp"
#include "evaluate.hpp"
#include "gnuplot.hpp"
#include "plant_presets.hpp"
#include "specs.hpp"

namespace bolter::analyze {
namespace {

using controller::ControllerGains;
using controller::ControllerType;
using nlohmann::json;
using plant::LinearPlant;

constexpr double kPi = std::numbers::pi;

// ---- What the paper prints (its statements, quoted so the report can set them beside ours) ----
namespace paper {
constexpr double kKp = 32.0;            // eq. 21
constexpr double kKd = 0.189;           // eq. 21
constexpr double kMu = 0.308;           // eq. 21
constexpr double kKq = 0.155;           // eq. 1 numerator, k_q
constexpr double kAp = 3434e-6;         // eq. 1, A_p in m^2
constexpr double kOmegaH = 20.9;        // eq. 1
constexpr double kXiH = 0.4;            // eq. 1 and Table 1
constexpr double kA2 = 436.81;          // eq. 1, s^2 / 436.81
constexpr double kA1 = 0.04;            // eq. 1, 0.04 s
constexpr double kGain = 45.1;          // eq. 1
constexpr double kLoopGain = 1444;      // eq. 25, (k_q / A_p) k_p
constexpr double kClDc = 1.038;         // eq. 25, the printed closed loop's DC gain
constexpr double kClA2 = 119585;        // eq. 25, s^2 / 119585
constexpr double kClA1 = 12.1978;       // eq. 25, (12.1978 / 119585) s
constexpr double kZvdOmega = 345.8105;  // after eq. 28
constexpr double kZvdZeta = 0.0176;     // after eq. 28
constexpr double kZvdT = 0.0182;        // eq. 28
constexpr double kFig6FopdPeak = 1.4;
constexpr double kFig6FopdSettle = 0.055;
constexpr double kFig6PdPeak = 1.1;
constexpr double kFig6PdSettle = 0.022;
constexpr double kClaimAmplitudeReductionPct = 75;
constexpr double kClaimSettleReductionPct = 60;
constexpr double kFig7FopdPeak = 1.5;
constexpr double kFig7ShapedPeak = 1.25;
constexpr double kClaimShapedReductionPct = 50;
constexpr double kMuMaxStated = 1.0;  // section 3.1: mu in (0, 1]
}  // namespace paper

// The spec used in part (b); the report explains the choice with numbers computed below.
constexpr double kDefaultWcg = 15.0;  // rad/s
constexpr double kDefaultPm = 60.0;   // deg
constexpr double kGainScales[] = {0.7, 1.0, 1.3};

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "—";
  return fmt::format("{:.{}g}", v, digits);
}
std::string num(const std::optional<double>& v, int digits = 4) {
  return v ? num(*v, digits) : std::string("—");
}

ControllerGains fopd(double kp, double kd, double mu) {
  ControllerGains g;
  g.type = ControllerType::kFoPd;
  g.kp = kp;
  g.kd = kd;
  g.mu = mu;
  return g;
}
ControllerGains pd(double kp, double kd) {
  ControllerGains g;
  g.type = ControllerType::kPd;
  g.kp = kp;
  g.kd = kd;
  g.mu = 1.0;
  return g;
}

// Text for a Markdown table cell: a literal '|' would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

struct Claim {
  std::string id;
  std::string statement;  // what the paper says
  std::string computed;   // what the software computes
  std::string verdict;    // holds | does not hold | cannot be reproduced
  std::string why;
};

struct LoopFacts {
  analysis::StabilityReport report;
  std::optional<double> slope_per_log;  // d arg L / d ln w at the gain crossover
  std::optional<analysis::OscillatoryMode> mode;
  std::string mode_note;
};

LoopFacts loop_facts(const LinearPlant& p, const ControllerGains& g) {
  LoopFacts f;
  f.report = analysis::analyze_stability(p, g);
  if (f.report.margins.gain_crossover_rad_s) {
    f.slope_per_log = phase_slope_per_log(p, g, *f.report.margins.gain_crossover_rad_s);
  }
  try {
    f.mode = analysis::dominant_oscillatory_mode(p, g);
    if (!f.mode) f.mode_note = "no complex pole pair";
  } catch (const std::exception& e) {
    f.mode_note = e.what();
  }
  return f;
}

std::string roots_text(const std::vector<analysis::Complex>& roots, std::size_t max = 4) {
  if (roots.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < roots.size() && i < max; ++i) {
    s += (i ? ", " : "") + fmt::format("{:.4g}{:+.4g}j", roots[i].real(), roots[i].imag());
  }
  if (roots.size() > max) s += fmt::format(" (+{} more)", roots.size() - max);
  return s;
}

// One row of the loop table.
std::string facts_row(const std::string& name, const LoopFacts& f) {
  const auto& m = f.report.margins;
  return fmt::format(
      "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", name, f.report.stable ? "yes" : "**no**",
      roots_text(f.report.rhp_roots), num(m.gain_crossover_rad_s), num(m.phase_margin_deg),
      num(m.phase_crossover_rad_s), num(m.gain_margin_db), num(f.slope_per_log, 3),
      f.mode ? fmt::format("{} rad/s, ζ = {}", num(f.mode->omega_n_rad_s), num(f.mode->zeta, 3))
             : f.mode_note);
}
constexpr const char* kFactsHeader =
    "| loop | stable | RHP roots | ω_cg (rad/s) | PM (deg) | ω_pc (rad/s) | GM (dB) | "
    "d arg L / d ln ω at ω_cg (rad) | dominant oscillatory mode |\n"
    "|---|---|---|---|---|---|---|---|---|\n";

struct Response {
  std::string label;
  StepRun run;
};

Response step(const std::string& label, const LinearPlant& p, const ControllerGains& g,
              std::optional<ShaperSpec> shaper, std::optional<double> duration) {
  StepRequest req;
  req.plant = p;
  req.controller.gains = g;
  req.controller.text = controller_spec_string(g);
  req.shaper = std::move(shaper);
  req.duration_s = duration;
  return {label, run_step_request(req)};
}

ShaperSpec zvd_spec(double w, double zeta) {
  ShaperSpec s;
  s.type = shaping::ShaperType::kZvd;
  s.omega = w;
  s.zeta = zeta;
  s.text = fmt::format("zvd:w={},zeta={}", w, zeta);
  return s;
}
ShaperSpec auto_zvd() {
  ShaperSpec s;
  s.type = shaping::ShaperType::kZvd;
  s.automatic = true;
  s.text = "auto:zvd";
  return s;
}

std::string metrics_row(const Response& r) {
  const auto& m = r.run.metrics;
  if (!m) {
    return fmt::format("| {} | {} | — | — | — | — | — | — | {} |\n", r.label,
                       r.run.stable ? "yes" : "**no**", r.run.metrics_note);
  }
  return fmt::format(
      "| {} | yes | {} | {} | {} | {} | {} | {} | {} |\n", r.label, num(m->peak),
      num(m->overshoot_pct), num(m->peak_time_s), num(m->rise_time_s), num(m->settling_time_2pct_s),
      num(m->settling_time_5pct_s),
      r.run.shaper
          ? fmt::format("ZVD at {} rad/s, ζ = {} (duration {} s)", num(r.run.shaper->omega_rad_s),
                        num(r.run.shaper->zeta, 3), num(r.run.shaper->duration_s()))
          : std::string(""));
}
constexpr const char* kMetricsHeader =
    "| response | stable | peak (m per m) | overshoot (%) | peak time (s) | rise 10–90 % (s) | "
    "settling 2 % (s) | settling 5 % (s) | shaper |\n|---|---|---|---|---|---|---|---|---|\n";

// The largest |y| that is still useful on a plot of unit steps (diverging responses are clipped).
std::pair<double, double> plot_range(const std::vector<Response>& rs) {
  double hi = 1.2;
  double lo = 0.0;
  for (const auto& r : rs) {
    if (!r.run.stable) continue;
    for (const double y : r.run.output) {
      hi = std::max(hi, y);
      lo = std::min(lo, y);
    }
  }
  const bool any_unstable =
      std::any_of(rs.begin(), rs.end(), [](const Response& r) { return !r.run.stable; });
  if (any_unstable) {
    hi = std::max(hi, 2.5);
    lo = std::min(lo, -0.5);
  }
  return {lo - 0.05, hi + 0.1};
}

// 1.5 x the longest 2 % settling time among the responses (the records run much longer).
std::optional<double> settled_span(const std::vector<Response>& rs) {
  double span = 0.0;
  for (const auto& r : rs) {
    if (r.run.metrics && r.run.metrics->settling_time_2pct_s) {
      span = std::max(span, 1.5 * *r.run.metrics->settling_time_2pct_s);
    }
  }
  return span > 0.0 ? std::optional<double>(span) : std::nullopt;
}

std::string plot_steps(const std::filesystem::path& dir, const std::string& file,
                       const std::string& title, const std::vector<Response>& rs,
                       std::optional<double> tmax = std::nullopt) {
  if (!tmax) tmax = settled_span(rs);
  Plot p;
  p.title = title;
  p.xlabel = "time t (s)";
  p.ylabel = "position x_p / step size (-)";
  const char* styles[] = {
      "linewidth 2", "linewidth 2 dashtype 2", "linewidth 2 dashtype 4", "linewidth 2 dashtype 5",
      "linewidth 1", "linewidth 1 dashtype 2"};
  std::size_t i = 0;
  for (const auto& r : rs) {
    p.series.push_back({r.label + (r.run.stable ? "" : " (unstable, clipped)"), r.run.time_s,
                        r.run.output, "lines", styles[i++ % 6]});
  }
  p.yrange = plot_range(rs);
  if (tmax) p.xrange = std::make_pair(0.0, *tmax);
  p.hlines = {1.0};
  render_png(p, (dir / file).string());
  return file;
}

double overshoot_or_nan(const Response& r) {
  return r.run.metrics ? r.run.metrics->overshoot_pct : std::nan("");
}
std::optional<double> settle2(const Response& r) {
  return r.run.metrics ? r.run.metrics->settling_time_2pct_s : std::nullopt;
}

}  // namespace

CommandResult run_paper(const PaperOptions& opt) {
  const double wcg = opt.wcg ? parse_finite_double(*opt.wcg, "--wcg") : kDefaultWcg;
  const double pm = opt.pm ? parse_finite_double(*opt.pm, "--pm") : kDefaultPm;
  if (!(wcg > 0.0)) throw SpecError("--wcg must be > 0 rad/s");
  if (!(pm > 0.0 && pm < 180.0)) throw SpecError("--pm must be in (0, 180) deg");
  const std::filesystem::path dir(opt.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error("paper --out " + opt.out_dir +
                             ": cannot create directory: " + ec.message());
  }

  std::vector<Claim> claims;
  std::vector<std::string> plots;
  std::ostringstream md;
  const LinearPlant plant = paper_plant();
  const LinearPlant t1 = table1_plant();

  md << "# The paper's claims against what bolter computes\n\n"
     << "Generated by `bolter-analyze paper`. Every number below is computed by the bolter "
        "libraries when this report is generated (common/analysis: exact fractional "
        "characteristic function, argument principle, Talbot inversion of the exact T(s); "
        "common/shaping; common/metrics); the paper's own figures appear only in the column "
        "\"the paper says\". Step responses are unit steps, their figures relative to the target 1 "
        "(the final value of these integrating loops) as common/metrics/README.md defines them: "
        "settling times are the last exit from the 2 % / 5 % band.\n\n";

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

  // ---------------------------------------------------------------- 1. Paper's controllers
  const ControllerGains c_fo = fopd(paper::kKp, paper::kKd, paper::kMu);
  const ControllerGains c_pd = pd(paper::kKp, paper::kKd);
  const LoopFacts f_fo = loop_facts(plant, c_fo);
  const LoopFacts f_pd = loop_facts(plant, c_pd);
  md << "## 1. The paper's controller C(s) = 32 (1 + 0.189 s^0.308) and the PD it implies\n\n"
     << "**Assumption (integer PD).** The paper never prints its integer PD. Its eq. 25 writes the "
        "closed loop with k_p (1 + k_d s) and numbers 1444 (1 + 0.189 s), i.e. the same "
        "K_p = 32, K_d = 0.189 with μ = 1, so that is the PD compared here: "
        "C_PD(s) = 32 (1 + 0.189 s), ideal derivative.\n\n"
     << kFactsHeader << facts_row("FO-PD 32(1+0.189 s^0.308)", f_fo)
     << facts_row("PD 32(1+0.189 s)", f_pd) << "\n"
     << "ω_cg: gain crossover with the smallest phase margin; ω_pc, GM: the phase crossover with "
        "the smallest |gain margin|. A flat phase (constraint 12) means d arg L / d ln ω = 0 at "
        "ω_cg.\n\n";
  {
    const auto& m = f_fo.report.margins;
    const std::string computed = fmt::format(
        "closed loop {}; PM = {} deg at ω_cg = {} rad/s; d arg L/d ln ω = {} rad",
        f_fo.report.stable ? "stable"
                           : "unstable (RHP roots " + roots_text(f_fo.report.rhp_roots) + ")",
        num(m.phase_margin_deg), num(m.gain_crossover_rad_s), num(f_fo.slope_per_log, 3));
    const bool flat = f_fo.slope_per_log && std::fabs(*f_fo.slope_per_log) < 0.02;
    claims.push_back({"S3",
                      "eq. 21, C(s) = 32(1+0.189 s^0.308), meets the phase-margin, flat-phase "
                      "and |L| = 1 constraints (a robust, stable loop)",
                      computed, f_fo.report.stable && flat ? "holds" : "does not hold",
                      f_fo.report.stable ? (flat ? "" : "the phase is not flat at the crossover")
                                         : "with eq. 1's plant this controller does not even "
                                           "stabilize the loop; no (ω_cg, φ_m) is stated to check "
                                           "the constraints against"});
  }
  {
    // Eq. 25: the paper's second-order closed loop.
    const double wn = std::sqrt(paper::kClA2);
    const double zeta = paper::kClA1 / (2.0 * wn);
    const double loop_gain = paper::kKp * plant.velocity_gain;
    const auto dc = std::abs(analysis::closed_loop(plant, c_pd, analysis::Complex(1e-9, 0.0)));
    std::string computed = fmt::format(
        "(k_q/A_p) k_p = {}; the PD loop is third order with T(0) = {}; its oscillatory mode: {}",
        num(loop_gain, 5), num(dc, 4),
        f_pd.mode ? fmt::format("ω_n = {} rad/s, ζ = {} (eq. 25's: ω_n = {}, ζ = {})",
                                num(f_pd.mode->omega_n_rad_s, 5), num(f_pd.mode->zeta, 3),
                                num(wn, 5), num(zeta, 3))
                  : f_pd.mode_note);
    const bool mode_close = f_pd.mode && std::fabs(f_pd.mode->omega_n_rad_s - wn) < 0.02 * wn &&
                            std::fabs(f_pd.mode->zeta - zeta) < 0.2 * zeta;
    // Eq. 25 holds if the loop is that second-order one: its DC gain and its mode. The plant's
    // integrator and resonance make the PD loop third order, so the DC gain decides as well.
    const bool dc_matches = std::fabs(dc - paper::kClDc) < 5e-3;
    claims.push_back({"E25",
                      "eq. 25: the closed loop with k_p(1+k_d s) is 1.038 / (s²/119585 + "
                      "(12.1978/119585) s + 1)",
                      computed, dc_matches && mode_close ? "holds" : "does not hold",
                      std::string("a type-1 loop has T(0) = 1, not 1.038, and the loop is third "
                                  "order, not second") +
                          (mode_close ? "; the printed ω_n, ζ do match the PD loop's dominant "
                                        "pole pair, i.e. eq. 25 is that mode (of the integer PD, "
                                        "not of the FO-PD)"
                                      : "; the printed ω_n, ζ do not match the PD loop's "
                                        "dominant pole pair either")});
    (void)paper::kLoopGain;
  }
  {
    const auto zvd =
        shaping::design_shaper(shaping::ShaperType::kZvd, paper::kZvdOmega, paper::kZvdZeta);
    const double t = zvd.duration_s();
    claims.push_back(
        {"E28", "ZVD with ω = 345.8105, ζ = 0.0176 has T = 2π/(ω√(1-ζ²)) = 0.0182 s",
         fmt::format("last impulse at {} s; amplitudes {}, {}, {}", num(t, 4),
                     num(zvd.impulses[0].amplitude, 4), num(zvd.impulses[1].amplitude, 4),
                     num(zvd.impulses[2].amplitude, 4)),
         std::fabs(t - paper::kZvdT) < 5e-5 ? "holds" : "does not hold",
         "arithmetic; note eq. 27 writes ω_h, ξ_h (the open-loop plant's) but uses "
         "the closed-loop mode of eq. 25"});
    std::string where =
        f_fo.report.stable
            ? (f_fo.mode ? fmt::format("the FO-PD loop's dominant mode is {} rad/s, ζ = {}",
                                       num(f_fo.mode->omega_n_rad_s), num(f_fo.mode->zeta, 3))
                         : "the FO-PD loop has no oscillatory mode")
            : "the FO-PD loop is unstable, so it has no mode to shape";
    // Designed for the FO-PD loop: that loop is stable and its dominant mode is the ZVD's.
    const bool fo_mode_is_zvds =
        f_fo.report.stable && f_fo.mode &&
        std::fabs(f_fo.mode->omega_n_rad_s - paper::kZvdOmega) < 0.02 * paper::kZvdOmega &&
        std::fabs(f_fo.mode->zeta - paper::kZvdZeta) < 0.2 * paper::kZvdZeta;
    claims.push_back(
        {"S4",
         "the ZVD (ω = 345.8105, ζ = 0.0176) is designed for the loop it shapes "
         "in Fig. 7 (the FO-PD loop)",
         where + (f_pd.mode ? fmt::format("; the PD loop's is {} rad/s, ζ = {}",
                                          num(f_pd.mode->omega_n_rad_s), num(f_pd.mode->zeta, 3))
                            : ""),
         fo_mode_is_zvds ? "holds" : "does not hold",
         "the design mode is the integer-PD loop's (eq. 25 uses k_d s)"});
  }

  // Figures 6 and 7 redone.
  const std::optional<double> fig_duration =
      f_pd.report.stable ? std::nullopt : std::optional<double>(1.0);
  std::vector<Response> fig6 = {
      step("FO-PD 32(1+0.189 s^0.308)", plant, c_fo, std::nullopt, std::nullopt),
      step("PD 32(1+0.189 s)", plant, c_pd, std::nullopt, fig_duration)};
  const double t6 = fig6[1].run.duration_s;
  fig6[0] = step(fig6[0].label, plant, c_fo, std::nullopt, std::min(t6, fig6[0].run.duration_s));
  constexpr double kPaperFigureSpan = 0.3;  // s: the PD loop's 345 rad/s ringing stays visible
  plots.push_back(plot_steps(dir, "fig6_paper_fopd_vs_pd.png",
                             "Fig. 6 redone: paper's FO-PD vs PD on eq. 1 (continuous, exact)",
                             fig6, std::min(t6, kPaperFigureSpan)));
  std::vector<Response> fig7 = {fig6[0]};
  fig7.push_back(step("ZVD(345.8 rad/s, ζ 0.0176) + FO-PD", plant, c_fo,
                      zvd_spec(paper::kZvdOmega, paper::kZvdZeta), fig6[0].run.duration_s));
  std::string auto_fo_note;
  try {
    fig7.push_back(step("ZVD on identified mode + FO-PD", plant, c_fo, auto_zvd(), std::nullopt));
  } catch (const std::exception& e) {
    auto_fo_note = e.what();
  }
  plots.push_back(plot_steps(dir, "fig7_paper_fopd_zvd.png",
                             "Fig. 7 redone: paper's FO-PD with and without the paper's ZVD", fig7,
                             std::min(fig6[0].run.duration_s, kPaperFigureSpan)));
  // The same ZVD on the loop it was designed for (the PD loop).
  std::vector<Response> fig7pd = {fig6[1], step("ZVD(345.8 rad/s, ζ 0.0176) + PD", plant, c_pd,
                                                zvd_spec(paper::kZvdOmega, paper::kZvdZeta), t6)};
  try {
    fig7pd.push_back(step("ZVD on identified mode + PD", plant, c_pd, auto_zvd(), t6));
  } catch (const std::exception& e) {
    md << "(auto ZVD on the PD loop failed: " << e.what() << ")\n\n";
  }
  plots.push_back(plot_steps(dir, "fig7_paper_pd_zvd.png",
                             "The paper's ZVD on the loop it fits: PD 32(1+0.189 s) with ZVD",
                             fig7pd, std::min(t6, kPaperFigureSpan)));

  md << "### Step responses (Figs. 6 and 7 redone)\n\n" << kMetricsHeader;
  for (const auto& r : fig6) md << metrics_row(r);
  for (std::size_t i = 1; i < fig7.size(); ++i) md << metrics_row(fig7[i]);
  for (std::size_t i = 1; i < fig7pd.size(); ++i) md << metrics_row(fig7pd[i]);
  if (!auto_fo_note.empty()) {
    md << "| ZVD on identified mode + FO-PD | — | — | — | — | — | — | — | cannot be designed: "
       << auto_fo_note << " |\n";
  }
  md << "\n![Fig. 6 redone](fig6_paper_fopd_vs_pd.png)\n\n![Fig. 7 "
        "redone](fig7_paper_fopd_zvd.png)\n\n"
     << "![The paper's ZVD on the PD loop](fig7_paper_pd_zvd.png)\n\n";

  {
    const auto& fo = fig6[0].run;
    const auto& pdr = fig6[1].run;
    claims.push_back({"F6a",
                      fmt::format("Fig. 6: FO-PD peak {}, settling {} s", paper::kFig6FopdPeak,
                                  paper::kFig6FopdSettle),
                      fo.metrics
                          ? fmt::format("peak {}, settling (2 %) {} s", num(fo.metrics->peak),
                                        num(fo.metrics->settling_time_2pct_s))
                          : "unstable: the response diverges",
                      fo.metrics && std::fabs(fo.metrics->peak - paper::kFig6FopdPeak) < 0.05
                          ? "holds"
                          : (fo.metrics ? "does not hold" : "cannot be reproduced"),
                      fo.metrics ? ""
                                 : "eq. 21 with eq. 1 gives an unstable loop, so no finite peak or "
                                   "settling time exists"});
    claims.push_back(
        {"F6b",
         fmt::format("Fig. 6: PD peak {}, settling {} s", paper::kFig6PdPeak, paper::kFig6PdSettle),
         pdr.metrics ? fmt::format("peak {}, settling (2 %) {} s", num(pdr.metrics->peak),
                                   num(pdr.metrics->settling_time_2pct_s))
                     : "unstable",
         pdr.metrics && std::fabs(pdr.metrics->peak - paper::kFig6PdPeak) < 0.05 ? "holds"
                                                                                 : "does not hold",
         pdr.metrics ? fmt::format("phase margin {} deg: a lightly damped loop",
                                   num(f_pd.report.margins.phase_margin_deg))
                     : ""});
    // Internal consistency of the 75 % / 60 % statement with the paper's own Fig. 6 numbers.
    const double own_amp =
        100.0 * (1.0 - (paper::kFig6FopdPeak - 1.0) / (paper::kFig6PdPeak - 1.0));
    const double own_settle = 100.0 * (1.0 - paper::kFig6FopdSettle / paper::kFig6PdSettle);
    std::string computed = fmt::format(
        "from the paper's own Fig. 6 numbers, FO-PD vs PD: overshoot change {} %, settling change "
        "{} % "
        "(negative = FO-PD worse)",
        num(own_amp, 3), num(own_settle, 3));
    if (fo.metrics && pdr.metrics) {
      computed += fmt::format("; computed: overshoot {} % vs {} %, settling {} s vs {} s",
                              num(fo.metrics->overshoot_pct), num(pdr.metrics->overshoot_pct),
                              num(fo.metrics->settling_time_2pct_s),
                              num(pdr.metrics->settling_time_2pct_s));
    } else {
      computed += "; computed: the FO-PD loop is unstable";
    }
    // Holds if the computed responses show (at least) the claimed reductions, less 5 points.
    bool reductions_hold = false;
    if (fo.metrics && pdr.metrics && pdr.metrics->overshoot_pct > 0 &&
        fo.metrics->settling_time_2pct_s && pdr.metrics->settling_time_2pct_s &&
        *pdr.metrics->settling_time_2pct_s > 0) {
      const double amp = 100.0 * (1.0 - fo.metrics->overshoot_pct / pdr.metrics->overshoot_pct);
      const double settle =
          100.0 * (1.0 - *fo.metrics->settling_time_2pct_s / *pdr.metrics->settling_time_2pct_s);
      reductions_hold = amp >= paper::kClaimAmplitudeReductionPct - 5.0 &&
                        settle >= paper::kClaimSettleReductionPct - 5.0;
    }
    claims.push_back(
        {"F6c",
         fmt::format(
             "FO-PD reduces the maximum amplitude by {} % and the settling time by {} % vs PD",
             paper::kClaimAmplitudeReductionPct, paper::kClaimSettleReductionPct),
         computed, reductions_hold ? "holds" : "does not hold",
         "the paper's own Fig. 6 numbers say the PD has the smaller peak and the "
         "shorter settling; with eq. 1 the FO-PD of eq. 21 is unstable"});
    const auto& shaped = fig7[1].run;
    claims.push_back(
        {"F7",
         fmt::format("Fig. 7: ZVD + FO-PD lowers the peak from {} to {} ({} % less overshoot)",
                     paper::kFig7FopdPeak, paper::kFig7ShapedPeak, paper::kClaimShapedReductionPct),
         shaped.metrics
             ? fmt::format("peak {} with ZVD vs {} without", num(shaped.metrics->peak),
                           num(fo.metrics ? fo.metrics->peak : std::nan("")))
             : "still unstable with the ZVD (a feedforward filter cannot move closed-loop poles)",
         !shaped.metrics || !fo.metrics
             ? "cannot be reproduced"
             : (std::fabs(shaped.metrics->peak - paper::kFig7ShapedPeak) < 0.05 &&
                        shaped.metrics->overshoot_pct <=
                            (1.0 - paper::kClaimShapedReductionPct / 100.0) *
                                fo.metrics->overshoot_pct
                    ? "holds"
                    : "does not hold"),
         fmt::format("also, Fig. 6 gives the unshaped FO-PD peak as {} and Fig. 7 as {}",
                     paper::kFig6FopdPeak, paper::kFig7FopdPeak)});
    if (fig7pd.size() > 1 && fig7pd[0].run.metrics && fig7pd[1].run.metrics) {
      const double o0 = fig7pd[0].run.metrics->overshoot_pct;
      const double o1 = fig7pd[1].run.metrics->overshoot_pct;
      claims.push_back({"F7pd", "(not claimed) the paper's ZVD on the PD loop it was designed for",
                        fmt::format("overshoot {} % → {} %, settling (2 %) {} s → {} s", num(o0),
                                    num(o1), num(settle2(fig7pd[0])), num(settle2(fig7pd[1]))),
                        "—", "shows what the paper's ZVD does where its design mode actually is"});
    }
  }

  // ---------------------------------------------------------------- 2. Section 3 tuning
  md << "## 2. Section 3's method with a sensible spec\n\n";
  const double plant_phase_deg =
      std::arg(plant.evaluate(analysis::Complex(0.0, wcg))) * 180.0 / kPi;
  const double p_only_limit = 2.0 * plant.zeta_h * plant.omega_h;  // Kp Kv < 2 zeta wh (Routh)
  md << fmt::format(
      "**Spec: ω_cg = {} rad/s, φ_m = {} deg.** Why: the plant's resonance is at ω_h = {} rad/s "
      "with ζ_h = {}; above it the plant's phase falls by 180 deg within about a decade, so a "
      "crossover is only robust below ω_h. A pure gain loop is stable only for K_p K_v < 2 ζ_h ω_h "
      "= {} 1/s (Routh), i.e. crossover ≲ {} rad/s; ω_cg = {} rad/s ({} ω_h) asks the derivative "
      "term for a moderate speed-up. The plant's own phase at ω_cg is {} deg, so φ_m = {} deg "
      "requires a lead of {} deg, which a PD^μ can supply, and φ_m = 60 deg is the usual choice "
      "for about 10 % overshoot in a second-order-like loop. (`--wcg`, `--pm` change it.)\n\n",
      num(wcg), num(pm), num(plant.omega_h), num(plant.zeta_h, 3), num(p_only_limit),
      num(p_only_limit), num(wcg), num(wcg / plant.omega_h, 2), num(plant_phase_deg), num(pm),
      num(pm - 180.0 - plant_phase_deg));

  const auto tuned_fo = analysis::tune_fopd(plant, wcg, pm);
  const auto tuned_pd = analysis::tune_pd(plant, wcg, pm);
  analysis::FopdTuningOptions paper_range;
  paper_range.mu_max = paper::kMuMaxStated;
  const auto tuned_fo_mu1 = analysis::tune_fopd(plant, wcg, pm, paper_range);
  json tuning = {{"fopd", tuning_json(tuned_fo)},
                 {"pd", tuning_json(tuned_pd)},
                 {"fopd_mu_le_1", tuning_json(tuned_fo_mu1)}};

  md << "| tuning | feasible | K_p | K_d | μ | achieved ω_cg (rad/s) | achieved PM (deg) | d arg "
        "L/dω "
        "(rad per rad/s) | closed loop stable | note "
        "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  const auto tune_row = [&](const std::string& name, const analysis::TuningResult& r) {
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", name,
                      r.feasible ? "yes" : "**no**", r.feasible ? num(r.gains.kp, 6) : "—",
                      r.feasible ? num(r.gains.kd, 6) : "—", r.feasible ? num(r.gains.mu, 6) : "—",
                      r.feasible ? num(r.gain_crossover_rad_s, 8) : "—",
                      r.feasible ? num(r.phase_margin_deg, 8) : "—",
                      r.feasible ? num(r.phase_slope_rad_per_rad_s, 3) : "—",
                      r.closed_loop_stable ? "yes" : "no",
                      r.feasible ? r.selection_rule : r.reason);
  };
  tune_row("FO-PD, μ ∈ (0, 2)", tuned_fo);
  tune_row("FO-PD, μ ∈ (0, 1] as section 3.1 states", tuned_fo_mu1);
  tune_row("integer PD, same (ω_cg, φ_m)", tuned_pd);
  md << "\n";
  claims.push_back(
      {"S3.1", "μ ∈ (0, 1] suffices for the three constraints on this plant",
       tuned_fo_mu1.feasible
           ? fmt::format("feasible with μ = {}", num(tuned_fo_mu1.gains.mu))
           : "infeasible: " + tuned_fo_mu1.reason +
                 (tuned_fo_mu1.feasible_crossovers_rad_s.empty()
                      ? fmt::format("; with μ ≤ 1 no crossover in {}…{} rad/s is feasible at "
                                    "φ_m = {} deg",
                                    num(1e-3 * plant.omega_h), num(1e2 * plant.omega_h), num(pm))
                      : ""),
       tuned_fo_mu1.feasible ? "holds" : "does not hold",
       tuned_fo.feasible ? fmt::format("at this spec the flat-phase solution needs μ = {}",
                                       num(tuned_fo.gains.mu))
                         : ""});

  Response fo_r{"", {}}, pd_r{"", {}};
  if (tuned_fo.feasible && tuned_pd.feasible) {
    const LoopFacts tf = loop_facts(plant, tuned_fo.gains);
    const LoopFacts tp = loop_facts(plant, tuned_pd.gains);
    // Independent check of the three constraints from the exact L(jw).
    const auto L = analysis::open_loop(plant, tuned_fo.gains, analysis::Complex(0.0, wcg));
    md << kFactsHeader << facts_row("tuned FO-PD", tf) << facts_row("tuned PD", tp) << "\n"
       << fmt::format(
              "Check of the FO-PD against the three constraints from the exact L(jω_cg): "
              "|L| − 1 = {:.3e}, 180 + arg L − φ_m = {:.3e} deg, d arg L/dω = {:.3e} rad per "
              "rad/s.\n\n",
              std::abs(L) - 1.0, 180.0 + std::arg(L) * 180.0 / kPi - pm,
              analysis::phase_slope(plant, tuned_fo.gains, wcg));

    const std::string fo_label = fmt::format("tuned FO-PD (μ = {})", num(tuned_fo.gains.mu, 3));
    fo_r = step(fo_label, plant, tuned_fo.gains, std::nullopt, std::nullopt);
    pd_r = step("tuned PD", plant, tuned_pd.gains, std::nullopt, std::nullopt);
    const double tb = std::max(fo_r.run.duration_s, pd_r.run.duration_s);
    fo_r = step(fo_label, plant, tuned_fo.gains, std::nullopt, tb);
    pd_r = step("tuned PD", plant, tuned_pd.gains, std::nullopt, tb);
    std::vector<Response> b6 = {fo_r, pd_r};
    std::vector<Response> b7 = {fo_r};
    std::vector<Response> b7pd = {pd_r};
    try {
      b7.push_back(
          step("ZVD on identified mode + tuned FO-PD", plant, tuned_fo.gains, auto_zvd(), tb));
    } catch (const std::exception& e) {
      md << "ZVD on the tuned FO-PD loop: cannot be designed: " << e.what() << "\n\n";
    }
    try {
      b7pd.push_back(
          step("ZVD on identified mode + tuned PD", plant, tuned_pd.gains, auto_zvd(), tb));
    } catch (const std::exception& e) {
      md << "ZVD on the tuned PD loop: cannot be designed: " << e.what() << "\n\n";
    }
    plots.push_back(plot_steps(
        dir, "fig6_tuned_fopd_vs_pd.png",
        fmt::format("Tuned to wcg = {} rad/s, PM = {} deg: FO-PD vs PD", num(wcg), num(pm)), b6));
    std::vector<Response> b7all = b7;
    b7all.insert(b7all.end(), b7pd.begin(), b7pd.end());
    plots.push_back(
        plot_steps(dir, "fig7_tuned_zvd.png",
                   "Tuned loops with and without a ZVD on the identified closed-loop mode", b7all));
    md << kMetricsHeader;
    for (const auto& r : b7all) md << metrics_row(r);
    md << "\n![tuned FO-PD vs PD](fig6_tuned_fopd_vs_pd.png)\n\n![tuned loops with "
          "ZVD](fig7_tuned_zvd.png)\n\n";

    if (fo_r.run.metrics && pd_r.run.metrics) {
      const auto& a = *fo_r.run.metrics;
      const auto& b = *pd_r.run.metrics;
      const bool better = a.overshoot_pct < b.overshoot_pct && settle2(fo_r) && settle2(pd_r) &&
                          *settle2(fo_r) < *settle2(pd_r);
      claims.push_back(
          {"C2", "FO-PD beats an integer PD in overshoot and settling (same spec)",
           fmt::format("overshoot {} % vs {} %; settling (2 %) {} s vs {} s", num(a.overshoot_pct),
                       num(b.overshoot_pct), num(a.settling_time_2pct_s),
                       num(b.settling_time_2pct_s)),
           better ? "holds" : "does not hold",
           fmt::format("both tuned to the same (ω_cg, φ_m); the FO-PD has the {} "
                       "overshoot and the {} settling time",
                       a.overshoot_pct < b.overshoot_pct ? "smaller" : "larger",
                       settle2(fo_r) && settle2(pd_r) && *settle2(fo_r) < *settle2(pd_r)
                           ? "shorter"
                           : "longer (or undefined)")});
    }
    if (b7.size() > 1 && b7[0].run.metrics && b7[1].run.metrics) {
      const double o0 = b7[0].run.metrics->overshoot_pct;
      const double o1 = b7[1].run.metrics->overshoot_pct;
      claims.push_back(
          {"C3", "a ZVD in front of the FO-PD loop halves the overshoot (50 %)",
           fmt::format("overshoot {} % → {} % ({} % less), settling (2 %) {} s → {} s", num(o0),
                       num(o1), num(o0 > 0 ? 100.0 * (1.0 - o1 / o0) : std::nan(""), 3),
                       num(settle2(b7[0])), num(settle2(b7[1]))),
           o0 > 0 && o1 <= 0.5 * o0 ? "holds" : "does not hold",
           "ZVD designed on the identified dominant closed-loop pole pair of the tuned FO-PD "
           "loop"});
    }

    // ---------------------------------------------------------------- 3. Robustness
    md << "## 3. Robustness: overshoot under a ±30 % plant gain change\n\n"
       << "The same tuned controllers on K_v × 0.7, 1.0, 1.3 (continuous, exact).\n\n"
       << "| K_v scale | FO-PD stable | FO-PD PM (deg) | FO-PD overshoot (%) | FO-PD settling 2 % "
          "(s) | PD stable | PD PM (deg) | PD overshoot (%) | PD settling 2 % (s) |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    std::vector<Response> rob;
    std::vector<double> fo_os;
    std::vector<double> pd_os;
    json robust = json::array();
    for (const double k : kGainScales) {
      LinearPlant pk = plant;
      pk.velocity_gain *= k;
      const auto sf = analysis::analyze_stability(pk, tuned_fo.gains);
      const auto sp = analysis::analyze_stability(pk, tuned_pd.gains);
      auto rf = step(fmt::format("FO-PD, Kv x {}", k), pk, tuned_fo.gains, std::nullopt, tb);
      auto rp = step(fmt::format("PD, Kv x {}", k), pk, tuned_pd.gains, std::nullopt, tb);
      fo_os.push_back(overshoot_or_nan(rf));
      pd_os.push_back(overshoot_or_nan(rp));
      md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", k,
                        sf.stable ? "yes" : "no", num(sf.margins.phase_margin_deg),
                        num(fo_os.back()), num(settle2(rf)), sp.stable ? "yes" : "no",
                        num(sp.margins.phase_margin_deg), num(pd_os.back()), num(settle2(rp)));
      robust.push_back({{"gain_scale", k},
                        {"fopd_overshoot_pct", fo_os.back()},
                        {"pd_overshoot_pct", pd_os.back()}});
      rob.push_back(std::move(rf));
      rob.push_back(std::move(rp));
    }
    // Overshoot against gain scale, finer sweep, for the plot.
    Plot po;
    po.title = "Overshoot against plant gain change (tuned FO-PD vs tuned PD)";
    po.xlabel = "plant gain K_v / nominal (-)";
    po.ylabel = "overshoot (%)";
    PlotSeries sfo{"tuned FO-PD", {}, {}, "linespoints", "linewidth 2"};
    PlotSeries spd{"tuned PD", {}, {}, "linespoints", "linewidth 2 dashtype 2"};
    for (int i = 0; i <= 16; ++i) {  // K_v x 0.6 .. 1.4
      const double k = 0.6 + 0.05 * i;
      LinearPlant pk = plant;
      pk.velocity_gain *= k;
      sfo.x.push_back(k);
      spd.x.push_back(k);
      sfo.y.push_back(overshoot_or_nan(step("", pk, tuned_fo.gains, std::nullopt, tb)));
      spd.y.push_back(overshoot_or_nan(step("", pk, tuned_pd.gains, std::nullopt, tb)));
    }
    po.series = {sfo, spd};
    render_png(po, (dir / "robust_overshoot.png").string());
    plots.push_back("robust_overshoot.png");
    plots.push_back(
        plot_steps(dir, "robust_steps.png", "Step responses at Kv x 0.7, 1.0, 1.3", rob));
    md << "\n![overshoot vs gain](robust_overshoot.png)\n\n![steps at three "
          "gains](robust_steps.png)\n\n";
    const auto spread = [](const std::vector<double>& v) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      return *hi - *lo;
    };
    const double sfo_spread = spread(fo_os);
    const double spd_spread = spread(pd_os);
    const bool finite =
        std::all_of(fo_os.begin(), fo_os.end(), [](double v) { return std::isfinite(v); }) &&
        std::all_of(pd_os.begin(), pd_os.end(), [](double v) { return std::isfinite(v); });
    claims.push_back(
        {"R",
         "with the flat phase, the overshoot stays (nearly) unchanged when the plant gain changes",
         fmt::format("overshoot over K_v × 0.7…1.3: FO-PD {}–{} % (spread {} points), PD {}–{} % "
                     "(spread {} points)",
                     num(*std::min_element(fo_os.begin(), fo_os.end())),
                     num(*std::max_element(fo_os.begin(), fo_os.end())), num(sfo_spread, 3),
                     num(*std::min_element(pd_os.begin(), pd_os.end())),
                     num(*std::max_element(pd_os.begin(), pd_os.end())), num(spd_spread, 3)),
         !finite ? "cannot be reproduced"
                 : (sfo_spread < 0.5 * spd_spread ? "holds" : "does not hold"),
         "verdict 'holds' needs the FO-PD's overshoot spread to be under half the PD's"});
    tuning["robustness"] = robust;
  } else {
    md << "The tuning is infeasible at this spec, so parts (b) and (c) cannot be computed: "
       << (tuned_fo.feasible ? "" : tuned_fo.reason) << " "
       << (tuned_pd.feasible ? "" : tuned_pd.reason) << "\n\n";
    claims.push_back({"C2", "tuned FO-PD vs PD", "tuning infeasible at the chosen spec",
                      "cannot be reproduced", tuned_fo.reason});
  }

  // ---------------------------------------------------------------- 4. Sampled loop
  if (tuned_fo.feasible && tuned_pd.feasible) {
    constexpr double kTs = 1e-3;  // the services' default control rate, 1 kHz
    md << "## 4. The same tuned loops sampled as the services run them (Ts = 1 ms)\n\n"
       << "common/simulation's lockstep loop (SampledShaper, then the discrete controller of "
          "common/controller with its default fractional approximation, then the exact ZOH "
          "plant); the deviation is from the exact continuous response above.\n\n"
       << "| loop | max \\|y_sampled − y_continuous\\| | overshoot (%) | settling 2 % (s) |\n"
          "|---|---|---|---|\n";
    std::vector<Response> sampled_plots;
    for (const auto* g : {&tuned_fo.gains, &tuned_pd.gains}) {
      StepRequest req;
      req.plant = plant;
      req.controller.gains = *g;
      req.controller.text = controller_spec_string(*g);
      req.ts_s = kTs;
      req.duration_s = fo_r.run.duration_s;
      const StepRun srun = run_step_request(req);
      const auto yc = analysis::closed_loop_step_at(plant, *g, srun.time_s);
      double worst = 0.0;
      for (std::size_t i = 0; i < yc.size(); ++i)
        worst = std::max(worst, std::fabs(srun.output[i] - yc[i]));
      const std::string name = g->type == ControllerType::kFoPd ? "tuned FO-PD" : "tuned PD";
      md << fmt::format("| {} | {:.3e} | {} | {} |\n", name, worst,
                        srun.metrics ? num(srun.metrics->overshoot_pct) : "—",
                        srun.metrics ? num(srun.metrics->settling_time_2pct_s) : "—");
      sampled_plots.push_back({name + ", sampled 1 kHz", srun});
    }
    sampled_plots.push_back({"tuned FO-PD, continuous", fo_r.run});
    sampled_plots.push_back({"tuned PD, continuous", pd_r.run});
    plots.push_back(plot_steps(dir, "sampled_vs_continuous.png",
                               "Sampled loop (Ts = 1 ms) against the exact continuous response",
                               sampled_plots));
    md << "\n![sampled vs continuous](sampled_vs_continuous.png)\n\n";
  }

  // ---------------------------------------------------------------- Summary (first in the file)
  std::ostringstream head;
  head << "## Summary of claims\n\n| # | the paper says | bolter computes | verdict | why "
          "|\n|---|---|---|---|---|\n";
  json jclaims = json::array();
  for (const auto& c : claims) {
    head << fmt::format("| {} | {} | {} | **{}** | {} |\n", c.id, cell(c.statement),
                        cell(c.computed), c.verdict, cell(c.why));
    jclaims.push_back({{"id", c.id},
                       {"statement", c.statement},
                       {"computed", c.computed},
                       {"verdict", c.verdict}});
  }
  head << "\n";
  std::string text = md.str();
  const auto first_section = text.find("## 0.");
  text.insert(first_section, head.str());

  const auto report_path = dir / "report.md";
  std::ofstream out(report_path);
  out << text;
  if (!out) throw std::runtime_error("paper: cannot write " + report_path.string());

  CommandResult result;
  result.json = {{"report", report_path.string()},
                 {"plots", plots},
                 {"claims", jclaims},
                 {"spec", {{"wcg_rad_s", wcg}, {"pm_deg", pm}}},
                 {"tuning", tuning}};
  return result;
}

}  // namespace bolter::analyze
