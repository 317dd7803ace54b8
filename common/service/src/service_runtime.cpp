#include "bolter/services/service_runtime.hpp"
#include <spdlog/spdlog.h>

#include <fmt/format.h>
#include <unistd.h>

#include <bolter/app/notify.hpp>

#include <ctime>
#include <iostream>
#include <stdexcept>

namespace bolter::services {

std::int64_t realtime_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

std::int64_t monotonic_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

ReadyGate::ReadyGate(std::string service, std::vector<MatchRequirement> reqs, std::string detail,
                     std::chrono::milliseconds report_after)
    : service_(std::move(service)),
      reqs_(std::move(reqs)),
      detail_(std::move(detail)),
      report_after_(report_after),
      t0_(std::chrono::steady_clock::now()),
      next_report_(t0_ + report_after) {}

bool ReadyGate::poll() {
  if (ready_) return true;
  std::string missing;
  for (const auto& r : reqs_) {
    const int m = r.matched();
    if (m < r.required)
      missing += fmt::format("{}{} {}/{}", missing.empty() ? "" : ", ", r.what, m, r.required);
  }
  const auto now = std::chrono::steady_clock::now();
  if (missing.empty()) {
    ready_ = true;
    const double s = std::chrono::duration<double>(now - t0_).count();
    std::cout << fmt::format("READY {}{}{} (all endpoints matched after {:.3f} s)", service_,
                             detail_.empty() ? "" : " ", detail_, s)
              << std::endl;
    app::notify_ready();
    return true;
  }
  if (now > next_report_) {
    spdlog::info("{}: still waiting for peers: {}", service_, missing);
    next_report_ += report_after_;
  }
  return false;
}

bool wait_until_ready(const std::string& service, const std::vector<MatchRequirement>& reqs,
                      const transport::ShutdownSignal& shutdown,
                      std::chrono::milliseconds report_after) {
  ReadyGate gate(service, reqs, {}, report_after);
  while (!gate.poll()) {
    // Waiting for peers (on other computers, perhaps not up yet) is alive, not hung.
    app::watchdog().kick();
    if (shutdown.wait_for(std::chrono::milliseconds(10))) return false;
  }
  return true;
}

std::string arm_qualified(const std::string& arm, std::string name) {
  return arm.empty() ? name : arm + "." + name;
}

std::string arm_qualified(const transport::Participant& participant, std::string name) {
  return arm_qualified(participant.arm(), std::move(name));
}

Heartbeat::Heartbeat(transport::Participant& participant, std::string service, double period_s)
    : writer_(participant.create_writer<msg::Heartbeat>("bolter/heartbeat")),
      service_(arm_qualified(participant, std::move(service))),
      vendor_(transport::to_string(participant.vendor())),
      period_s_(period_s) {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  host_ = host;
}

void Heartbeat::beat(msg::HealthLevel level, const std::string& message, std::uint64_t tick) {
  msg::Heartbeat h;
  h.service(service_.substr(0, 64));
  h.header().seq(++seq_);
  h.header().tick(tick);
  h.header().stamp_ns(realtime_ns());
  h.health(level);
  h.message(message.substr(0, 128));
  h.vendor(vendor_.substr(0, 16));
  h.host(host_.substr(0, 64));
  h.pid(static_cast<std::uint32_t>(::getpid()));
  h.period_s(period_s_);
  writer_.write(h);
}

}  // namespace bolter::services
