#include "identify_cmd.hpp"

#include <fmt/format.h>
#include <bolter/config/params.hpp>
#include <bolter/recorder/bag.hpp>
#include <bolter/recorder/sample_codec.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "bolter/analysis/mode.hpp"
#include "bolter/analysis/tuning.hpp"
#include "bolter/identification/deadband.hpp"
#include "evaluate.hpp"
#include "specs.hpp"

namespace bolter::analyze {
namespace {

struct Reading {
  double position = 0.0;
  double spool = 0.0;
};

double recorded_sample_time(const recorder::BagReader& bag, std::string& source) {
  for (const auto& f : bag.files()) {
    if (f.role != "params") continue;
    source = f.path;
    return config::parse_params(f.content, f.path).sample_time_s();
  }
  throw SpecError(bag.file().string() +
                  ": the recording holds no parameter file; give the sample time with --ts");
}

nlohmann::json interval_json(const identification::Interval& i) {
  return {{"value", i.value},
          {"ci95", {i.lower, i.upper}},
          {"relative_std_error", i.relative_std_error}};
}

// The valve's dead band bracketed from the same record (identification/deadband.hpp), in the
// recorded command's unit (the normalised spool position), with the lower bracket corrected by
// the linear estimate's Kv (0 when there is none: no correction).
nlohmann::json deadband_json(const identification::Record& record, double velocity_gain) {
  identification::DeadbandOptions o;
  o.velocity_gain = velocity_gain;
  identification::DeadbandEstimate d;
  try {
    d = identification::estimate_deadband(record, o);
  } catch (const std::invalid_argument& e) {  // too short a record for its windows
    return {{"determined", false}, {"message", e.what()}};
  }
  nlohmann::json j = {{"determined", d.determined},
                      {"value", d.value},
                      {"lower", d.lower},
                      {"onsets", d.onsets},
                      {"rest_windows", d.rest_windows},
                      {"message", d.message}};
  // JSON has no infinity: an unknown upper bracket is null.
  j["upper"] = std::isfinite(d.upper) ? nlohmann::json(d.upper) : nlohmann::json(nullptr);
  return j;
}

struct RetuneSpec {
  double wcg = 0.0;
  double pm = 0.0;
  std::string shaper = "zvd";
};

RetuneSpec parse_retune(const std::string& text) {
  RetuneSpec r;
  bool wcg = false, pm = false;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, end - at);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      throw SpecError("--retune: '" + item + "' is not KEY=VALUE (keys: wcg, pm, shaper)");
    }
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "wcg") {
      r.wcg = check_param("controller.tuning.wcg_rad_s", parse_finite_double(value, "--retune wcg"),
                          "--retune wcg");
      wcg = true;
    } else if (key == "pm") {
      r.pm = check_param("controller.tuning.phase_margin_deg",
                         parse_finite_double(value, "--retune pm"), "--retune pm");
      pm = true;
    } else if (key == "shaper") {
      parse_shaper_type(value);  // throws naming the known types
      r.shaper = value;
    } else {
      throw SpecError("--retune: unknown key '" + key + "' (keys: wcg, pm, shaper)");
    }
    at = end + 1;
  }
  if (!wcg || !pm) throw SpecError("--retune needs wcg=RAD_S and pm=DEG, got '" + text + "'");
  return r;
}

// The controller and shaper designed on the identified plant, and the parameter-file lines that
// make the joint use them (a per-joint override: plant, controller gains, shaper mode).
nlohmann::json retune(const identification::Estimate& e, int joint, const RetuneSpec& spec,
                      int& exit_code) {
  const analysis::TuningResult t = analysis::tune_fopd(e.plant, spec.wcg, spec.pm);
  nlohmann::json j = tuning_json(t);
  j["spec"] = {{"wcg_rad_s", spec.wcg}, {"pm_deg", spec.pm}, {"shaper", spec.shaper}};
  if (!t.feasible) {
    exit_code = 1;
    return j;
  }
  const auto mode = analysis::dominant_oscillatory_mode(e.plant, t.gains);
  std::string shaper_line = "    shaper: {type: none}\n";
  if (mode) {
    j["shaper_mode"] = {{"omega_rad_s", mode->omega_n_rad_s}, {"zeta", mode->zeta}};
    shaper_line =
        fmt::format("    shaper: {{type: {}, design: {{omega_rad_s: {:.17g}, zeta: {:.17g}}}}}\n",
                    spec.shaper, mode->omega_n_rad_s, mode->zeta);
  }
  j["params_change"] =
      fmt::format("joints:\n  {}:\n", joint) +
      fmt::format(
          "    plant: {{model: linear, preset: custom, gain_scale: 1.0, linear: "
          "{{velocity_gain: {:.17g}, omega_h_rad_s: {:.17g}, zeta_h: {:.17g}}}}}\n",
          e.plant.velocity_gain, e.plant.omega_h, e.plant.zeta_h) +
      fmt::format(
          "    controller: {{type: fopd, gains: {{kp: {:.17g}, kd: {:.17g}, mu: {:.17g}}}}}\n",
          t.gains.kp, t.gains.kd, t.gains.mu) +
      shaper_line;
  return j;
}

}  // namespace

BagRecord record_from_bag(const std::string& file, int joint, const std::optional<double>& ts) {
  if (joint < 1 || joint > 6) {
    throw SpecError("--joint must be 1..6, got " + std::to_string(joint));
  }
  const recorder::BagReader bag(file);
  recorder::SampleFilter filter;
  for (const auto& t : bag.topics()) {
    if (t.type_name == "bolter::msg::JointState") filter.topic_ids.push_back(t.id);
  }
  if (filter.topic_ids.empty()) {
    throw SpecError(file + ": no JointState topic in this recording");
  }
  std::map<std::uint64_t, Reading> by_tick;  // re-deliveries collapse by tick
  bag.for_each_sample(filter, [&](const recorder::SampleView& v) {
    msg::JointState s;
    if (recorder::decode(v.data, s) && s.joint() == joint) {
      by_tick[s.header().tick()] = {s.position(), s.spool_position()};
    }
    return true;
  });
  if (by_tick.size() < 2) {
    throw SpecError(file + ": " + std::to_string(by_tick.size()) + " JointState samples of joint " +
                    std::to_string(joint) + "; nothing to identify");
  }
  // The longest run of consecutive ticks.
  auto best_begin = by_tick.begin(), run_begin = by_tick.begin();
  std::size_t best_len = 1, run_len = 1, runs = 1;
  for (auto it = std::next(by_tick.begin()), prev = by_tick.begin(); it != by_tick.end();
       prev = it++) {
    if (it->first == prev->first + 1) {
      ++run_len;
    } else {
      ++runs;
      run_begin = it;
      run_len = 1;
    }
    if (run_len > best_len) {
      best_len = run_len;
      best_begin = run_begin;
    }
  }
  BagRecord out;
  out.first_tick = best_begin->first;
  out.gaps = runs - 1;
  if (ts) {
    out.record.sample_time_s = *ts;
    out.ts_source = "--ts";
  } else {
    out.record.sample_time_s = recorded_sample_time(bag, out.ts_source);
  }
  auto it = best_begin;
  for (std::size_t k = 0; k < best_len; ++k, ++it) {
    out.record.y.push_back(it->second.position);
    const auto next = std::next(it);
    out.record.u.push_back(k + 1 < best_len ? next->second.spool : 0.0);
  }
  return out;
}

CommandResult run_identify(const IdentifyOptions& opt) {
  const double jv = parse_finite_double(opt.joint, "--joint");
  const int joint = static_cast<int>(jv);
  if (static_cast<double>(joint) != jv) {
    throw SpecError("--joint must be an integer 1..6, got '" + opt.joint + "'");
  }
  std::optional<double> ts;
  if (opt.ts) {
    ts = parse_finite_double(*opt.ts, "--ts");
    if (!(*ts > 0.0)) throw SpecError("--ts must be > 0 s");
  }
  const BagRecord br = record_from_bag(opt.bag, joint, ts);
  const identification::Estimate e = identification::identify_linear(br.record);
  CommandResult r;
  r.json = {{"bag", opt.bag},
            {"joint", joint},
            {"samples", e.samples},
            {"first_tick", br.first_tick},
            {"tick_gaps", br.gaps},
            {"sample_time_s", br.record.sample_time_s},
            {"sample_time_from", br.ts_source},
            {"identified", e.ok},
            {"excited", e.excited},
            {"message", e.message}};
  r.json["deadband"] = deadband_json(br.record, e.ok ? e.velocity_gain.value : 0.0);
  if (!e.ok) {
    r.json["reason"] = e.message;
    r.exit_code = 1;
    return r;
  }
  r.json["velocity_gain"] = interval_json(e.velocity_gain);
  r.json["omega_h_rad_s"] = interval_json(e.omega_h);
  r.json["zeta_h"] = interval_json(e.zeta_h);
  r.json["fit"] = {{"vaf", e.vaf}, {"nrms", e.nrms}, {"residual_rms_m", e.residual_rms}};
  r.json["mode_sensitivity"] = e.mode_sensitivity;
  if (opt.retune) {
    if (!e.excited) {
      r.json["reason"] = "--retune refused: " + e.message;
      r.exit_code = 1;
      return r;
    }
    r.json["retune"] = retune(e, joint, parse_retune(*opt.retune), r.exit_code);
  }
  return r;
}

}  // namespace bolter::analyze
