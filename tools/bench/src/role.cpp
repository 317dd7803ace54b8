#include "role.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "ping_driver.hpp"
#include "stats.hpp"

namespace bolter::bench {

namespace {

constexpr int kReportFd = 3;
constexpr int kExitNotMatched = 3;
constexpr int kExitStopped = 4;
constexpr int kExitNoGo = 5;
constexpr int kExitIncomplete = 6;

void report(const std::string& line) {
  const std::string text = line + "\n";
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(kReportFd, text.data() + done, text.size() - done);
    if (n <= 0) {
      throw std::runtime_error("cannot write to the orchestrator's report pipe (fd 3)");
    }
    done += static_cast<std::size_t>(n);
  }
}

std::unique_ptr<Endpoint> make_endpoint(const RoleConfig& cfg, OnEcho on_echo) {
  if (cfg.impl == "udp") {
    return make_udp_endpoint(cfg, std::move(on_echo));
  }
  if (cfg.impl == "raw" && cfg.vendor == "fast") {
    return make_raw_fast_endpoint(cfg, std::move(on_echo));
  }
  if (cfg.impl == "raw" && cfg.vendor == "cyclone") {
    return make_raw_cyclone_endpoint(cfg, std::move(on_echo));
  }
  if (cfg.impl == "transport") {
    return make_transport_endpoint(cfg, std::move(on_echo));
  }
  throw std::invalid_argument("unknown implementation '" + cfg.impl + "' / vendor '" + cfg.vendor +
                              "'");
}

// CPU time (user + system, all threads) this process has used so far, in microseconds.
double cpu_us() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const auto us = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_usec);
  };
  return us(ru.ru_utime) + us(ru.ru_stime);
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int run_role(const RoleConfig& cfg) {
  // Block the stop signals before any DDS thread exists so every thread inherits the mask and
  // the signal is only ever consumed below, where shutdown is orderly.
  sigset_t stop_set;
  sigemptyset(&stop_set);
  sigaddset(&stop_set, SIGTERM);
  sigaddset(&stop_set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_set, nullptr);

  const auto t0 = std::chrono::steady_clock::now();
  const bool is_ping = cfg.role == "ping";
  Endpoint* endpoint = nullptr;
  std::unique_ptr<PingDriver> driver;
  OnEcho on_echo;
  if (is_ping) {
    driver = std::make_unique<PingDriver>(cfg.warmup, cfg.round_trips,
                                          [&endpoint](std::uint64_t seq) { endpoint->send(seq); });
    on_echo = [d = driver.get()](std::uint64_t seq) { d->on_echo(seq); };
  }
  auto ep = make_endpoint(cfg, on_echo);
  endpoint = ep.get();
  const std::string info = ep->ready_info();
  report(info.empty() ? "READY" : "READY " + info);

  const timespec poll_interval{0, 1'000'000};
  while (!ep->matched()) {
    if (std::chrono::steady_clock::now() - t0 > cfg.match_timeout) {
      std::cerr << cfg.role << ": no match within " << cfg.match_timeout.count() << " ms\n";
      return kExitNotMatched;
    }
    if (sigtimedwait(&stop_set, nullptr, &poll_interval) > 0) {
      return kExitStopped;
    }
  }
  const double match_ms = ms_since(t0);
  report("MATCHED ms=" + std::to_string(match_ms));
  const double cpu_at_match = cpu_us();

  if (!is_ping) {
    int sig = 0;
    sigwait(&stop_set, &sig);
    // CPU spent since both sides matched: the echoes, plus the vendor's idle housekeeping.
    report("CPU us=" + std::to_string(cpu_us() - cpu_at_match));
    ep.reset();  // orderly deletion of the entities (and their shared-memory segments)
    return 0;
  }

  std::string line;
  if (!std::getline(std::cin, line) || line != "GO") {
    std::cerr << "ping: expected GO from the orchestrator\n";
    return kExitNoGo;
  }
  const double cpu_at_go = cpu_us();
  const bool completed =
      driver->run(cfg.resend_after, std::chrono::steady_clock::now() + cfg.run_timeout);
  const double ping_cpu = cpu_us() - cpu_at_go;
  ep.reset();  // no receive callback runs after this
  const PingOutcome out = driver->finish();
  const RttStats s = summarize(out.rtt_ns);
  const nlohmann::json j = {{"completed", completed}, {"count", s.count},
                            {"min_us", s.min_us},     {"median_us", s.median_us},
                            {"mean_us", s.mean_us},   {"p90_us", s.p90_us},
                            {"p99_us", s.p99_us},     {"max_us", s.max_us},
                            {"resends", out.resends}, {"measured_resends", out.measured_resends},
                            {"match_ms", match_ms},   {"cpu_us", ping_cpu}};
  report("RESULT " + j.dump());
  return completed ? 0 : kExitIncomplete;
}

}  // namespace bolter::bench
