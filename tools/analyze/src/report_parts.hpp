// `bolter-analyze paper`, its parts: what the paper prints, the shared helpers (loop facts,
// step responses, table rows, plots) and one function per report section. report.cpp puts the
// sections together; each section appends its Markdown to Report::md, its claims to
// Report::claims and its figures to Report::plots.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>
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

namespace bolter::analyze::paper_report {

using controller::ControllerGains;
using controller::ControllerType;
using nlohmann::json;
using plant::LinearPlant;

inline constexpr double kPi = std::numbers::pi;

// ---- What the paper prints (its statements, quoted so the report can set them beside ours) ----
namespace paper {
inline constexpr double kKp = 32.0;            // eq. 21
inline constexpr double kKd = 0.189;           // eq. 21
inline constexpr double kMu = 0.308;           // eq. 21
inline constexpr double kKq = 0.155;           // eq. 1 numerator, k_q
inline constexpr double kAp = 3434e-6;         // eq. 1, A_p in m^2
inline constexpr double kOmegaH = 20.9;        // eq. 1
inline constexpr double kXiH = 0.4;            // eq. 1 and Table 1
inline constexpr double kA2 = 436.81;          // eq. 1, s^2 / 436.81
inline constexpr double kA1 = 0.04;            // eq. 1, 0.04 s
inline constexpr double kGain = 45.1;          // eq. 1
inline constexpr double kLoopGain = 1444;      // eq. 25, (k_q / A_p) k_p
inline constexpr double kClDc = 1.038;         // eq. 25, the printed closed loop's DC gain
inline constexpr double kClA2 = 119585;        // eq. 25, s^2 / 119585
inline constexpr double kClA1 = 12.1978;       // eq. 25, (12.1978 / 119585) s
inline constexpr double kZvdOmega = 345.8105;  // after eq. 28
inline constexpr double kZvdZeta = 0.0176;     // after eq. 28
inline constexpr double kZvdT = 0.0182;        // eq. 28
inline constexpr double kFig6FopdPeak = 1.4;
inline constexpr double kFig6FopdSettle = 0.055;
inline constexpr double kFig6PdPeak = 1.1;
inline constexpr double kFig6PdSettle = 0.022;
inline constexpr double kClaimAmplitudeReductionPct = 75;
inline constexpr double kClaimSettleReductionPct = 60;
inline constexpr double kFig7FopdPeak = 1.5;
inline constexpr double kFig7ShapedPeak = 1.25;
inline constexpr double kClaimShapedReductionPct = 50;
inline constexpr double kMuMaxStated = 1.0;  // section 3.1: mu in (0, 1]
}  // namespace paper

// The spec used in part (b); the report explains the choice with numbers computed below.
inline constexpr double kDefaultWcg = 15.0;  // rad/s
inline constexpr double kDefaultPm = 60.0;   // deg
inline constexpr double kGainScales[] = {0.7, 1.0, 1.3};

std::string num(double v, int digits = 4);
std::string num(const std::optional<double>& v, int digits = 4);

ControllerGains fopd(double kp, double kd, double mu);
ControllerGains pd(double kp, double kd);

// Text for a Markdown table cell: a literal '|' would end the cell.
std::string cell(const std::string& text);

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

LoopFacts loop_facts(const LinearPlant& p, const ControllerGains& g);

std::string roots_text(const std::vector<analysis::Complex>& roots, std::size_t max = 4);

// One row of the loop table.
std::string facts_row(const std::string& name, const LoopFacts& f);
inline constexpr const char* kFactsHeader =
    "| loop | stable | RHP roots | ω_cg (rad/s) | PM (deg) | ω_pc (rad/s) | GM (dB) | "
    "d arg L / d ln ω at ω_cg (rad) | dominant oscillatory mode |\n"
    "|---|---|---|---|---|---|---|---|---|\n";

struct Response {
  std::string label;
  StepRun run;
};

Response step(const std::string& label, const LinearPlant& p, const ControllerGains& g,
              std::optional<ShaperSpec> shaper, std::optional<double> duration);

ShaperSpec zvd_spec(double w, double zeta);
ShaperSpec auto_zvd();

std::string metrics_row(const Response& r);
inline constexpr const char* kMetricsHeader =
    "| response | stable | peak (m per m) | overshoot (%) | peak time (s) | rise 10–90 % (s) | "
    "settling 2 % (s) | settling 5 % (s) | shaper |\n|---|---|---|---|---|---|---|---|---|\n";

// The largest |y| that is still useful on a plot of unit steps (diverging responses are clipped).
std::pair<double, double> plot_range(const std::vector<Response>& rs);

// 1.5 x the longest 2 % settling time among the responses (the records run much longer).
std::optional<double> settled_span(const std::vector<Response>& rs);

// Renders the responses as DIR/file (PNG) and returns `file`.
std::string plot_steps(const std::filesystem::path& dir, const std::string& file,
                       const std::string& title, const std::vector<Response>& rs,
                       std::optional<double> tmax = std::nullopt);

double overshoot_or_nan(const Response& r);
std::optional<double> settle2(const Response& r);

// The report being written: where its figures go, what it found, its Markdown so far.
struct Report {
  std::filesystem::path dir;
  std::vector<Claim> claims;
  std::vector<std::string> plots;
  std::ostringstream md;
  LinearPlant plant;  // eq. 1 (the `paper` preset)
  LinearPlant t1;     // the `table1` preset
};

// Section 0: eq. 1 against its own arithmetic and Table 1.
void model_section(Report& rep);

// Section 1: the paper's FO-PD and the PD it implies, eqs. 21, 25, 28, Figs. 6 and 7 redone.
void paper_controllers_section(Report& rep);

// Section 2's outcome, which sections 3 and 4 build on.
struct Tuned {
  analysis::TuningResult fo;
  analysis::TuningResult pd;
  json tuning;            // the tunings for --json (section 3 adds "robustness")
  Response fo_r{"", {}};  // the tuned loops' step responses (when both tunings are feasible)
  Response pd_r{"", {}};
  double tb = 0.0;  // the common duration of those responses
  bool feasible() const { return fo.feasible && pd.feasible; }
};

// Section 2: section 3's method tuned to (wcg, pm), FO-PD against PD, with and without a ZVD.
Tuned tuning_section(Report& rep, double wcg, double pm);

// Section 3: the tuned loops under a ±30 % plant gain change (both tunings feasible).
void robustness_section(Report& rep, Tuned& t);

// Section 4: the tuned loops sampled at the services' 1 kHz (both tunings feasible).
void sampled_section(Report& rep, const Tuned& t);

// Section 5: the load-robustness grid at (wcg, pm), its summary and the verdict on the paper's
// load claim (claim L); adds "load_robustness" to t.tuning.
void load_section(Report& rep, Tuned& t, double wcg, double pm);

}  // namespace bolter::analyze::paper_report
