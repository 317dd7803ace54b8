#include "rtt_table.hpp"

#include <fnmatch.h>

#include <fmt/core.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "role.hpp"

namespace bolter::bench {
namespace {

// The project's target: the transport adds at most this much to the raw API's median.
constexpr double kOverheadTargetPct = 10.0;

const std::vector<std::string> kPairs = {"fast-fast", "cyclone-cyclone", "fast-cyclone",
                                         "cyclone-fast"};
const std::vector<std::string> kProfiles = {"control", "command", "status"};

Row simple_row(std::string name, Kind kind, bool reliable) {
  Row r;
  r.name = std::move(name);
  r.kind = kind;
  r.reliable = reliable;
  return r;
}

Row dds_row(const std::string& impl, const std::string& ping, const std::string& pong,
            const std::string& qos) {
  Row r;
  r.name = impl + "/" + ping + "-" + pong + "/" + qos;
  r.ping_impl = r.pong_impl = impl;
  r.ping_vendor = ping;
  r.pong_vendor = pong;
  r.qos = qos;
  if (impl == "transport") {
    r.reference = "raw/" + ping + "-" + pong + "/" + qos;
  }
  return r;
}

double middle(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Verdict {
  std::optional<double> overhead_pct;
  std::string text;  // "PASS", "MISS", "n/a", ""
};

Verdict verdict_for(const Row& row, const Result& res, const std::vector<Row>& rows,
                    const std::vector<Result>& results) {
  if (row.reference.empty()) {
    return {};
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].name == row.reference && results[i].ok && res.ok && results[i].median_us > 0) {
      const double pct = (res.median_us / results[i].median_us - 1.0) * 100.0;
      return {pct, pct <= kOverheadTargetPct ? "PASS" : "MISS"};
    }
  }
  return {std::nullopt, "n/a"};
}

}  // namespace

// Each transport row runs right after its raw reference, so slow drifts of the machine hit both.
std::vector<Row> all_rows() {
  std::vector<Row> rows;
  rows.push_back(simple_row("udp", Kind::kUdp, false));
  rows.push_back(simple_row("ddsperf/best-effort", Kind::kDdsperf, false));
  rows.push_back(simple_row("ddsperf/reliable", Kind::kDdsperf, true));
  for (const auto& pair : kPairs) {
    const auto dash = pair.find('-');
    const std::string ping = pair.substr(0, dash);
    const std::string pong = pair.substr(dash + 1);
    for (const auto& qos : kProfiles) {
      rows.push_back(dds_row("raw", ping, pong, qos));
      rows.push_back(dds_row("transport", ping, pong, qos));
    }
  }
  return rows;
}

std::vector<Row> select_rows(const std::vector<Row>& rows, const std::string& filter) {
  if (filter.empty()) {
    return rows;
  }
  std::vector<std::string> patterns;
  std::stringstream ss(filter);
  for (std::string p; std::getline(ss, p, ',');) {
    if (!p.empty()) {
      patterns.push_back(p);
    }
  }
  std::vector<Row> out;
  for (const auto& p : patterns) {
    if (std::none_of(rows.begin(), rows.end(),
                     [&](const Row& r) { return fnmatch(p.c_str(), r.name.c_str(), 0) == 0; })) {
      throw CLI::ValidationError("--rows", "pattern '" + p + "' matches no row (see --list)");
    }
  }
  for (const auto& r : rows) {
    if (std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) {
          return fnmatch(p.c_str(), r.name.c_str(), 0) == 0;
        })) {
      out.push_back(r);
    }
  }
  return out;
}

// Parses the last statistics line of ddsperf ping, e.g.
// "[6555] 5.000  vm:6545 size 76 mean 19.683us min 11.666us 50% 18.474us 90% 20.218us 99% 48.241us
// max 1586.807us cnt 25295"
std::optional<Result> parse_ddsperf(const std::vector<std::string>& lines) {
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    std::istringstream in(*it);
    std::vector<std::string> tok;
    for (std::string t; in >> t;) {
      tok.push_back(t);
    }
    auto value = [&](const std::string& key) -> std::optional<double> {
      for (std::size_t i = 0; i + 1 < tok.size(); ++i) {
        if (tok[i] == key) {
          try {
            return std::stod(tok[i + 1]);  // stod stops at the "us" suffix
          } catch (const std::exception&) {
            return std::nullopt;
          }
        }
      }
      return std::nullopt;
    };
    const auto cnt = value("cnt");
    const auto med = value("50%");
    const auto p99 = value("99%");
    const auto max = value("max");
    if (!cnt || !med || !p99 || !max || *cnt <= 0) {
      continue;
    }
    // ddsperf records (now - ping's source timestamp) / 2 per pong, i.e. HALF the round trip
    // (ddsperf.c, process_pong); doubled here so the row compares with the others. Check:
    // cnt x 2 x mean is about 1 s, since the ping runs back to back for the whole second.
    Result r;
    r.ok = true;
    r.count = static_cast<std::size_t>(*cnt);
    r.median_us = 2.0 * *med;
    r.p99_us = 2.0 * *p99;
    r.max_us = 2.0 * *max;
    r.min_us = 2.0 * value("min").value_or(0.0);
    r.mean_us = 2.0 * value("mean").value_or(0.0);
    r.p90_us = 2.0 * value("90%").value_or(0.0);
    return r;
  }
  return std::nullopt;
}

// One row over its repeats: the median of the per-run medians (and p90, p99, mean), the
// extremes of min and max, summed counts. A single failed run fails the row.
Result combine(const std::vector<Result>& rs) {
  for (std::size_t k = 0; k < rs.size(); ++k) {
    if (!rs[k].ok) {
      Result bad = rs[k];
      if (rs.size() > 1) {
        bad.error = fmt::format("run {}: {}", k + 1, bad.error);
      }
      return bad;
    }
  }
  if (rs.size() == 1) {
    Result one = rs.front();
    one.run_medians_us = {one.median_us};
    return one;
  }
  Result c;
  c.ok = true;
  std::vector<double> med, p90, p99, mean, cpu;
  c.min_us = rs.front().min_us;
  for (const auto& r : rs) {
    med.push_back(r.median_us);
    p90.push_back(r.p90_us);
    p99.push_back(r.p99_us);
    mean.push_back(r.mean_us);
    cpu.push_back(r.cpu_per_rt_us);
    c.count += r.count;
    c.min_us = std::min(c.min_us, r.min_us);
    c.max_us = std::max(c.max_us, r.max_us);
    c.resends += r.resends;
    c.measured_resends += r.measured_resends;
    c.match_ms = std::max(c.match_ms, r.match_ms);
    c.shm_leftovers += r.shm_leftovers;
  }
  c.run_medians_us = med;
  c.median_us = middle(med);
  c.p90_us = middle(p90);
  c.p99_us = middle(p99);
  c.mean_us = middle(mean);
  c.cpu_per_rt_us = middle(cpu);
  return c;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::string fmt_us(double v) {
  return v >= 1000.0 ? fmt::format("{:.0f}", v) : fmt::format("{:.1f}", v);
}

void print_table(const Settings& st, const std::vector<Row>& rows,
                 const std::vector<Result>& results, bool private_shm) {
  fmt::print("bolter-bench-rtt: round trip of a JointState-sized sample ({} B serialized)\n",
             bolter::bench::kJointStateWireBytes);
  fmt::print(
      "  {} round trips after {} warm-up, ping and pong in separate processes, "
      "CLOCK_MONOTONIC, times in us\n",
      st.round_trips, st.warmup);
  if (st.repeat > 1) {
    fmt::print("  {} runs per row: median of the run medians / p99s, max of the maxima, n summed\n",
               st.repeat);
  }
  fmt::print("  load average (1/5/15 min) before {}, after {}; CPU placement: {}\n", st.load_before,
             st.load_after,
             st.pin == "none"   ? "scheduler"
             : st.pin == "same" ? "both on CPU 0"
                                : "pong 0, ping 1");
  fmt::print(
      "  ddsperf rows: its last 1 s statistics line, doubled (ddsperf prints half the round "
      "trip); n = round trips in that second\n");
  fmt::print("  cpu/rt: CPU time of ping + pong process per round trip (user + system)\n");
  fmt::print("  resent: pings resent after {} ms without echo, during warm-up / measurement\n",
             st.resend_after.count());
  fmt::print(
      "  target: transport median <= raw API median + {:.0f} % (same vendors, same QoS)"
      "{}\n\n",
      kOverheadTargetPct, private_shm ? "" : "  [warning: /dev/shm not private]");
  const std::string head =
      fmt::format("{:<34} {:>6} {:>8} {:>8} {:>8} {:>7} {:>7} {:>8}  {}", "setup", "n", "median",
                  "p99", "max", "cpu/rt", "resent", "vs raw", "target");
  fmt::print("{}\n{}\n", head, std::string(head.size() + 4, '-'));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = results[i];
    if (!r.ok) {
      fmt::print("{:<34} FAILED: {}\n", rows[i].name, r.error);
      continue;
    }
    const Verdict v = verdict_for(rows[i], r, rows, results);
    const std::string over = v.overhead_pct ? fmt::format("{:+.1f}%", *v.overhead_pct) : "";
    const std::string resent =
        rows[i].kind == Kind::kDdsperf
            ? "-"
            : fmt::format("{}/{}", r.resends - r.measured_resends, r.measured_resends);
    const std::string cpu = r.cpu_per_rt_us > 0 ? fmt_us(r.cpu_per_rt_us) : "-";
    fmt::print("{:<34} {:>6} {:>8} {:>8} {:>8} {:>7} {:>7} {:>8}  {}\n", rows[i].name, r.count,
               fmt_us(r.median_us), fmt_us(r.p99_us), fmt_us(r.max_us), cpu, resent, over, v.text);
  }
  std::fflush(stdout);
}

void write_json(const std::string& path, const Settings& st, const std::vector<Row>& rows,
                const std::vector<Result>& results) {
  nlohmann::json rows_json = nlohmann::json::array();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = results[i];
    const Verdict v = verdict_for(rows[i], r, rows, results);
    nlohmann::json j = {{"name", rows[i].name}, {"ok", r.ok}};
    if (!r.ok) {
      j["error"] = r.error;
    } else {
      j.update({{"count", r.count},
                {"min_us", r.min_us},
                {"median_us", r.median_us},
                {"mean_us", r.mean_us},
                {"p90_us", r.p90_us},
                {"p99_us", r.p99_us},
                {"max_us", r.max_us},
                {"resends", r.resends},
                {"measured_resends", r.measured_resends},
                {"match_ms", r.match_ms},
                {"shm_leftovers", r.shm_leftovers},
                {"run_medians_us", r.run_medians_us},
                {"cpu_per_rt_us", r.cpu_per_rt_us}});
    }
    if (!rows[i].reference.empty()) {
      j["reference"] = rows[i].reference;
      j["verdict"] = v.text;
      j["overhead_pct"] = v.overhead_pct ? nlohmann::json(*v.overhead_pct) : nlohmann::json();
      for (std::size_t k = 0; k < rows.size(); ++k) {
        if (rows[k].name == rows[i].reference && results[k].ok && r.ok &&
            results[k].cpu_per_rt_us > 0 && r.cpu_per_rt_us > 0) {
          j["cpu_overhead_pct"] = (r.cpu_per_rt_us / results[k].cpu_per_rt_us - 1.0) * 100.0;
        }
      }
    }
    rows_json.push_back(j);
  }
  const nlohmann::json doc = {{"tool", "bolter-bench-rtt"},
                              {"payload_bytes", bolter::bench::kJointStateWireBytes},
                              {"round_trips", st.round_trips},
                              {"warmup", st.warmup},
                              {"repeat", st.repeat},
                              {"pin", st.pin},
                              {"load_before", st.load_before},
                              {"load_after", st.load_after},
                              {"overhead_target_pct", kOverheadTargetPct},
                              {"rows", rows_json}};
  std::ofstream out(path);
  if (!out) {
    throw std::runtime_error("cannot write --json file '" + path + "'");
  }
  out << doc.dump(2) << "\n";
}

}  // namespace bolter::bench
