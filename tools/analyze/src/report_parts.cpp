// The paper report's shared helpers: number formatting, loop facts, step responses, table rows
// and plots.
#include <cmath>

#include "report_parts.hpp"

namespace bolter::analyze::paper_report {

std::string num(double v, int digits) {
  if (!std::isfinite(v)) return "—";
  return fmt::format("{:.{}g}", v, digits);
}
std::string num(const std::optional<double>& v, int digits) {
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

std::string cell(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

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

std::string roots_text(const std::vector<analysis::Complex>& roots, std::size_t max) {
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
                       std::optional<double> tmax) {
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

}  // namespace bolter::analyze::paper_report
