// bolter-bench-rtt: round trip of a JointState-sized sample through the project transport, the
// raw vendor APIs, Cyclone's ddsperf and plain UDP, measured in one run and printed as a table.
//
// The orchestrator (this process without --child) starts, per row, a pong process and a ping
// process (itself with --child, or ddsperf), waits until both report matched endpoints, lets the
// ping run and collects its summary. See tools/bench/README.md.
#include <fnmatch.h>
#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <fmt/core.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "role.hpp"
#include "rtt_table.hpp"

#ifndef BOLTER_DDSPERF
#define BOLTER_DDSPERF "/usr/bin/ddsperf"
#endif

namespace fs = std::filesystem;
using bolter::bench::ChildProcess;
using bolter::bench::RoleConfig;
using namespace bolter::bench;  // the rows and results of rtt_table.hpp
using Clock = std::chrono::steady_clock;

namespace {

// KS topic of ddsperf: the "size" argument counts its 12-byte fixed part, so KS of size
// 80 - 4 (encapsulation header) = 76 carries the same serialized bytes as one JointState.
constexpr std::size_t kDdsperfSize = bolter::bench::kJointStateWireBytes - 4;
// ddsperf prints one statistics line per second; 4 s leaves start-up in the first lines and at
// least two full seconds of round trips before the last line (which is the one reported).
constexpr int kDdsperfSeconds = 4;
constexpr std::chrono::milliseconds kStopGrace{5000};

// /dev/shm is shared across network namespaces. A private tmpfs on it, in a mount namespace of
// our own, takes every segment Fast DDS creates (even after a SIGKILL) with the last process.
bool make_private_shm() {
  if (::unshare(CLONE_NEWNS) != 0) {
    return false;
  }
  if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
    return false;
  }
  return ::mount("bolter-bench-shm", "/dev/shm", "tmpfs", MS_NOSUID | MS_NODEV,
                 "mode=1777,size=512m") == 0;
}

// Files in /dev/shm now; with the private tmpfs every one is a leftover of the last row.
std::size_t count_and_clear_shm(bool private_shm) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
    ++n;
    if (private_shm) {
      fs::remove_all(e.path(), ec);
    }
  }
  return n;
}

std::string slug(const std::string& name) {
  std::string s = name;
  std::replace(s.begin(), s.end(), '/', '_');
  return s;
}

void dump_log_tail(const fs::path& log) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    lines.push_back(l);
  }
  const std::size_t from = lines.size() > 15 ? lines.size() - 15 : 0;
  std::cerr << "  --- " << log.string() << " (last lines)\n";
  for (std::size_t i = from; i < lines.size(); ++i) {
    std::cerr << "  | " << lines[i] << "\n";
  }
}

std::vector<std::string> child_args(const Settings& st, const Row& row, const std::string& role,
                                    std::size_t row_index, int udp_port) {
  const bool ping = role == "ping";
  const std::string impl = row.kind == Kind::kUdp ? "udp" : (ping ? row.ping_impl : row.pong_impl);
  const std::string vendor = ping ? row.ping_vendor : row.pong_vendor;
  // Fresh topic names per row, so a row can never see a straggler of the previous one.
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(row_index);
  return {st.self_exe,
          "--child",
          role,
          "--impl",
          impl,
          "--vendor",
          vendor.empty() ? "none" : vendor,
          "--qos",
          row.qos.empty() ? "none" : row.qos,
          "--topic-ping",
          "bench_rtt_ping_" + tag,
          "--topic-pong",
          "bench_rtt_pong_" + tag,
          "--round-trips",
          std::to_string(st.round_trips),
          "--warmup",
          std::to_string(st.warmup),
          "--udp-port",
          std::to_string(udp_port),
          "--resend-ms",
          std::to_string(st.resend_after.count()),
          "--match-timeout-ms",
          std::to_string(st.match_timeout.count()),
          "--run-timeout-ms",
          std::to_string(st.run_timeout.count())};
}

// Reads report lines until one starts with `prefix`; the rest of the line, or an error text.
std::optional<std::string> expect_line(ChildProcess& c, const std::string& prefix,
                                       Clock::time_point deadline, std::string& error,
                                       const std::string& who) {
  for (;;) {
    auto line = c.read_line(deadline);
    if (!line) {
      error =
          who + (c.eof() ? " exited before reporting " : " timed out before reporting ") + prefix;
      if (c.eof()) {
        if (auto status = c.wait_until(Clock::now() + std::chrono::seconds(2))) {
          error += " (" + bolter::bench::describe_wait_status(*status) + ")";
        }
      }
      return std::nullopt;
    }
    if (line->rfind(prefix, 0) == 0) {
      return line->substr(prefix.size());
    }
  }
}

Result run_dds_like_row(const Settings& st, const Row& row, std::size_t index) {
  Result res;
  const fs::path pong_log = st.log_dir / (slug(row.name) + ".pong.log");
  const fs::path ping_log = st.log_dir / (slug(row.name) + ".ping.log");
  auto fail = [&](const std::string& why) {
    res.ok = false;
    res.error = why;
    return res;
  };
  ChildProcess pong({.argv = child_args(st, row, "pong", index, 0),
                     .report_fd = 3,
                     .stdin_pipe = false,
                     .log_path = pong_log.string(),
                     .cpu = st.pong_cpu});
  const auto match_deadline = Clock::now() + st.match_timeout + std::chrono::seconds(5);
  std::string error;
  auto ready = expect_line(pong, "READY", match_deadline, error, "pong");
  if (!ready) {
    return fail(error);
  }
  int port = 0;
  if (const auto at = ready->find("port="); at != std::string::npos) {
    port = std::stoi(ready->substr(at + 5));
  }
  ChildProcess ping({.argv = child_args(st, row, "ping", index, port),
                     .report_fd = 3,
                     .stdin_pipe = true,
                     .log_path = ping_log.string(),
                     .cpu = st.ping_cpu});
  auto ping_matched = expect_line(ping, "MATCHED", match_deadline, error, "ping");
  if (!ping_matched) {
    return fail(error);
  }
  if (!expect_line(pong, "MATCHED", match_deadline, error, "pong")) {
    return fail(error);
  }
  ping.write_line("GO");
  auto result = expect_line(ping, "RESULT ",
                            Clock::now() + st.run_timeout + std::chrono::seconds(5), error, "ping");
  if (!result) {
    return fail(error);
  }
  const auto j = nlohmann::json::parse(*result);
  res.count = j.at("count").get<std::size_t>();
  res.median_us = j.at("median_us").get<double>();
  res.p99_us = j.at("p99_us").get<double>();
  res.max_us = j.at("max_us").get<double>();
  res.min_us = j.at("min_us").get<double>();
  res.mean_us = j.at("mean_us").get<double>();
  res.p90_us = j.at("p90_us").get<double>();
  res.resends = j.at("resends").get<std::uint64_t>();
  res.measured_resends = j.at("measured_resends").get<std::uint64_t>();
  res.match_ms = j.at("match_ms").get<double>();
  const int ping_status = ping.wait_until(Clock::now() + kStopGrace).value_or(-1);
  const int pong_status = pong.stop(kStopGrace);
  std::string ignored;
  if (auto cpu =
          expect_line(pong, "CPU us=", Clock::now() + std::chrono::seconds(1), ignored, "pong")) {
    // CPU of both processes per round trip (warm-up included on both sides): unlike latency,
    // hardly affected by other load on the machine, so it shows the cost the transport adds.
    const double total = j.at("cpu_us").get<double>() + std::stod(*cpu);
    res.cpu_per_rt_us = total / static_cast<double>(st.round_trips + st.warmup);
  }
  if (!j.at("completed").get<bool>()) {
    return fail(fmt::format("only {} of {} round trips within {} ms", res.count, st.round_trips,
                            st.run_timeout.count()));
  }
  if (ping_status != 0 || pong_status != 0) {
    return fail("ping " + bolter::bench::describe_wait_status(ping_status) + ", pong " +
                bolter::bench::describe_wait_status(pong_status));
  }
  res.ok = true;
  return res;
}

Result run_ddsperf_row(const Settings& st, const Row& row) {
  Result res;
  std::vector<std::string> common = {BOLTER_DDSPERF};
  if (!row.reliable) {
    common.push_back("-u");
  }
  std::vector<std::string> pong_args = common;
  // Bounded by -D as a backstop only; it is stopped with SIGTERM once the ping is done.
  pong_args.insert(pong_args.end(), {"-D", "60", "pong"});
  std::vector<std::string> ping_args = common;
  const std::string initwait = "initwait:" + std::to_string(st.match_timeout.count() / 1000);
  ping_args.insert(ping_args.end(), {"-D", std::to_string(kDdsperfSeconds), "-Q", "minmatch:1",
                                     "-Q", initwait, "ping", "size", std::to_string(kDdsperfSize)});
  const fs::path pong_log = st.log_dir / (slug(row.name) + ".pong.log");
  const fs::path ping_log = st.log_dir / (slug(row.name) + ".ping.log");
  ChildProcess pong({.argv = pong_args,
                     .report_fd = 1,
                     .stdin_pipe = false,
                     .log_path = pong_log.string(),
                     .cpu = st.pong_cpu});
  ChildProcess ping({.argv = ping_args,
                     .report_fd = 1,
                     .stdin_pipe = false,
                     .log_path = ping_log.string(),
                     .cpu = st.ping_cpu});
  std::vector<std::string> lines;
  const auto deadline =
      Clock::now() + st.match_timeout + std::chrono::seconds(kDdsperfSeconds + 10);
  while (auto line = ping.read_line(deadline)) {
    lines.push_back(*line);
  }
  const int ping_status = ping.wait_until(Clock::now() + kStopGrace).value_or(-1);
  pong.stop(kStopGrace);
  auto parsed = parse_ddsperf(lines);
  if (!parsed) {
    res.error = "no statistics line from ddsperf ping (" +
                bolter::bench::describe_wait_status(ping_status) + ")";
    std::ofstream(ping_log, std::ios::app) << "--- stdout:\n";
    for (const auto& l : lines) {
      std::ofstream(ping_log, std::ios::app) << l << "\n";
    }
    return res;
  }
  if (ping_status != 0) {
    parsed->ok = false;
    parsed->error = "ddsperf ping " + bolter::bench::describe_wait_status(ping_status);
  }
  return *parsed;
}

int child_main(int argc, char** argv) {
  CLI::App app{"bolter-bench-rtt child (started by the orchestrator)"};
  RoleConfig cfg;
  long long resend_ms = 100, match_ms = 15000, run_ms = 60000;
  app.add_option("--child", cfg.role)->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--impl", cfg.impl)->required()->check(CLI::IsMember({"udp", "raw", "transport"}));
  app.add_option("--vendor", cfg.vendor)->required();
  app.add_option("--qos", cfg.qos)->required();
  app.add_option("--topic-ping", cfg.topic_ping)->required();
  app.add_option("--topic-pong", cfg.topic_pong)->required();
  app.add_option("--round-trips", cfg.round_trips)->required();
  app.add_option("--warmup", cfg.warmup)->required();
  app.add_option("--udp-port", cfg.udp_port);
  app.add_option("--domain", cfg.domain);
  app.add_option("--resend-ms", resend_ms);
  app.add_option("--match-timeout-ms", match_ms);
  app.add_option("--run-timeout-ms", run_ms);
  CLI11_PARSE(app, argc, argv);
  cfg.resend_after = std::chrono::milliseconds(resend_ms);
  cfg.match_timeout = std::chrono::milliseconds(match_ms);
  cfg.run_timeout = std::chrono::milliseconds(run_ms);
  try {
    return bolter::bench::run_role(cfg);
  } catch (const std::exception& e) {
    std::cerr << cfg.role << " (" << cfg.impl << "/" << cfg.vendor << "/" << cfg.qos
              << "): " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--child") {
    return child_main(argc, argv);
  }
  CLI::App app{
      "Round trip of a JointState-sized sample: project transport (every vendor pairing and QoS "
      "profile) against the raw vendor APIs, Cyclone's ddsperf and plain UDP, in one run.\n"
      "Runs only inside a private network namespace: use tools/bench/run-bench.sh."};
  Settings st;
  std::string rows_filter;
  std::string json_path;
  bool list = false;
  bool keep_logs = false;
  long long resend_ms = 100, match_s = 15, row_timeout_s = 0;
  app.add_option("--round-trips", st.round_trips, "measured round trips per row")
      ->check(CLI::Range(1, 10'000'000));
  app.add_option("--warmup", st.warmup, "round trips before measuring")
      ->check(CLI::Range(0, 10'000'000));
  app.add_option("--rows", rows_filter,
                 "comma-separated glob patterns of rows to run, e.g. 'udp,*/cyclone-cyclone/*' "
                 "(default: all; see --list)");
  app.add_option("--json", json_path, "also write the results as JSON to this file");
  app.add_option("--resend-ms", resend_ms, "resend a ping after this long without its echo")
      ->check(CLI::Range(1, 10000));
  app.add_option("--match-timeout", match_s, "seconds allowed for discovery per row")
      ->check(CLI::Range(1, 600));
  app.add_option(
         "--row-timeout", row_timeout_s,
         "seconds allowed for the round trips of one row (default: 30 + 2 ms per round trip)")
      ->check(CLI::Range(1, 3600));
  app.add_option("--repeat", st.repeat,
                 "run every row this many times (round-robin) and report the median of the runs")
      ->check(CLI::Range(1, 100));
  app.add_option("--pin", st.pin,
                 "CPU placement of ping and pong: none (the scheduler's), same (both on CPU 0), "
                 "split (pong on CPU 0, ping on CPU 1)")
      ->check(CLI::IsMember({"none", "same", "split"}));
  app.add_flag("--list", list, "print the row names and exit");
  app.add_flag("--keep-logs", keep_logs, "keep the per-process logs (printed path)");
  CLI11_PARSE(app, argc, argv);

  const std::vector<Row> every = all_rows();
  std::vector<Row> rows;
  try {
    rows = select_rows(every, rows_filter);
  } catch (const CLI::Error& e) {
    return app.exit(e);
  }
  if (list) {
    for (const auto& r : rows) {
      fmt::print("{}\n", r.name);
    }
    return 0;
  }
  if (std::getenv("BOLTER_ISOLATED_NETNS") == nullptr) {
    std::cerr << "bolter-bench-rtt: refusing to start DDS participants outside a private network "
                 "namespace (BOLTER_ISOLATED_NETNS is unset); run it through "
                 "tools/bench/run-bench.sh or tools/bolter-isolated\n";
    return 2;
  }
  const bool private_shm = make_private_shm();
  if (!private_shm) {
    std::cerr << "bolter-bench-rtt: warning: could not mount a private /dev/shm; leftovers of "
                 "killed Fast DDS processes would stay in the shared one\n";
  }

  if (st.pin != "none") {
    st.pong_cpu = 0;
    st.ping_cpu = st.pin == "same" ? 0 : 1;
  }
  st.resend_after = std::chrono::milliseconds(resend_ms);
  st.match_timeout = std::chrono::seconds(match_s);
  st.run_timeout = row_timeout_s > 0
                       ? std::chrono::milliseconds(row_timeout_s * 1000)
                       : std::chrono::milliseconds(
                             30000 + 2 * static_cast<long long>(st.round_trips + st.warmup));
  st.self_exe = fs::read_symlink("/proc/self/exe").string();
  char log_template[] = "/tmp/bolter-bench-rtt.XXXXXX";
  if (::mkdtemp(log_template) == nullptr) {
    std::cerr << "bolter-bench-rtt: cannot create a log directory in /tmp\n";
    return 2;
  }
  st.log_dir = log_template;

  // Rows run round-robin over the repeats, so a slow phase of the machine spreads over every
  // row instead of hitting one row's repeats.
  const std::size_t repeat = st.repeat;
  st.load_before = load_average();
  std::vector<std::vector<Result>> runs(rows.size());
  bool all_ok = true;
  std::size_t launch = 0;
  for (std::size_t rep = 0; rep < repeat; ++rep) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& row = rows[i];
      std::cerr << fmt::format("[{}/{}] {} ...", rep * rows.size() + i + 1, repeat * rows.size(),
                               row.name)
                << std::flush;
      const auto t0 = Clock::now();
      Result res;
      try {
        res = row.kind == Kind::kDdsperf ? run_ddsperf_row(st, row)
                                         : run_dds_like_row(st, row, launch++);
      } catch (const std::exception& e) {
        res.ok = false;
        res.error = e.what();
      }
      res.shm_leftovers = count_and_clear_shm(private_shm);
      const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
      if (res.ok) {
        std::cerr << fmt::format(" median {} us ({:.1f} s)", fmt_us(res.median_us), secs);
        if (res.shm_leftovers > 0) {
          std::cerr << fmt::format(", {} files left in /dev/shm", res.shm_leftovers);
        }
        std::cerr << "\n";
      } else {
        all_ok = false;
        std::cerr << " FAILED: " << res.error << "\n";
        for (const char* side : {".ping.log", ".pong.log"}) {
          const fs::path log = st.log_dir / (slug(row.name) + side);
          if (fs::exists(log)) {
            dump_log_tail(log);
          }
        }
      }
      runs[i].push_back(std::move(res));
    }
  }
  std::vector<Result> results;
  results.reserve(rows.size());
  for (const auto& r : runs) {
    results.push_back(combine(r));
  }
  st.load_after = load_average();

  print_table(st, rows, results, private_shm);
  int rc = all_ok ? 0 : 1;
  if (!json_path.empty()) {
    try {
      write_json(json_path, st, rows, results);
    } catch (const std::exception& e) {
      std::cerr << "bolter-bench-rtt: " << e.what() << "\n";
      rc = 2;
    }
  }
  if (keep_logs) {
    std::cerr << "logs kept in " << st.log_dir.string() << "\n";
  } else {
    std::error_code ec;
    fs::remove_all(st.log_dir, ec);
  }
  return rc;
}
