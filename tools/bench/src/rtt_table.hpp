#pragma once
// bolter-bench-rtt's rows and results: which setups run, how repeats combine, how ddsperf's
// output is read, and the table and JSON the run prints (main.cpp runs the processes).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bolter::bench {

enum class Kind { kUdp, kDdsperf, kDds };

struct Row {
  std::string name;
  Kind kind = Kind::kDds;
  std::string ping_impl, ping_vendor, pong_impl, pong_vendor, qos;
  bool reliable = true;   // ddsperf rows
  std::string reference;  // transport rows: the raw row with the same vendors and QoS
};

struct Result {
  bool ok = false;
  std::string error;
  std::size_t count = 0;
  double median_us = 0, p99_us = 0, max_us = 0, min_us = 0, mean_us = 0, p90_us = 0;
  std::uint64_t resends = 0;           // pings resent (no echo within --resend-ms), in total
  std::uint64_t measured_resends = 0;  // ... of which after the warm-up
  double match_ms = 0;
  std::size_t shm_leftovers = 0;
  std::vector<double> run_medians_us;  // one per repeat
  double cpu_per_rt_us = 0;            // ping + pong CPU time per round trip (0 = unknown)
};

struct Settings {
  std::size_t round_trips = 20000;
  std::size_t warmup = 1000;
  std::chrono::milliseconds resend_after{100};
  std::chrono::milliseconds match_timeout{15000};
  std::chrono::milliseconds run_timeout{0};
  std::string self_exe;
  std::filesystem::path log_dir;
  std::size_t repeat = 1;
  std::string pin = "none";  // --pin
  int ping_cpu = -1, pong_cpu = -1;
  std::string load_before, load_after;  // /proc/loadavg: 1, 5 and 15 min
};

// Every row, each transport row right after its raw reference.
std::vector<Row> all_rows();
// The rows matching comma-separated glob patterns (empty: all); throws CLI::ValidationError
// naming a pattern that matches no row.
std::vector<Row> select_rows(const std::vector<Row>& rows, const std::string& filter);
// The last statistics line of ddsperf ping, as a round-trip result (nullopt: none found).
std::optional<Result> parse_ddsperf(const std::vector<std::string>& lines);
// One row over its repeats.
Result combine(const std::vector<Result>& rs);
std::string load_average();
std::string fmt_us(double v);
void print_table(const Settings& st, const std::vector<Row>& rows,
                 const std::vector<Result>& results, bool private_shm);
// Throws std::runtime_error when the file cannot be written.
void write_json(const std::string& path, const Settings& st, const std::vector<Row>& rows,
                const std::vector<Result>& results);

}  // namespace bolter::bench
