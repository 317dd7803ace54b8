#include "loop_core.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <thread>

namespace bolter::bench::loop {

namespace {

constexpr double kDt = 1e-3;     // simulated step, s
constexpr double kTarget = 0.1;  // every controller's target position, m
constexpr double kKp = 40.0;     // the floor law: u = kp (target - q)
constexpr double kKd = 8.0;      // the floor plant's damping: dv/dt = u - kd v

void sleep_until(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = t_ns / 1000000000;
  ts.tv_nsec = t_ns % 1000000000;
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// Nearest rank: the smallest value with at least p % of the samples at or below it.
std::int64_t percentile(const std::vector<std::int64_t>& sorted, double p) {
  if (sorted.empty()) return 0;
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  rank = std::clamp<std::size_t>(rank, 1, sorted.size());
  return sorted[rank - 1];
}

class SpinGuard {
 public:
  explicit SpinGuard(std::atomic_flag& f) : f_(f) {
    while (f_.test_and_set(std::memory_order_acquire)) {
    }
  }
  ~SpinGuard() { f_.clear(std::memory_order_release); }
  SpinGuard(const SpinGuard&) = delete;
  SpinGuard& operator=(const SpinGuard&) = delete;

 private:
  std::atomic_flag& f_;
};

}  // namespace

std::int64_t monotonic_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

// The controller's velocity estimate would need state per joint; the floor law uses the
// position only (u = kp (target - q)), the plant's damping keeps it stable.
double controller_command(int /*joint*/, double position) { return kKp * (kTarget - position); }

Plant::Plant(const Config& cfg) : cfg_(cfg) {
  if (cfg_.mode == "realtime") latencies_ns_.reserve(cfg_.ticks + kRing);
}

void Plant::on_command(int joint, std::uint64_t tick, double u) {
  if (joint < 1 || joint > kJoints) return;
  const auto j = static_cast<std::size_t>(joint - 1);
  if (cfg_.mode == "realtime") {
    latest_u_[j].store(u, std::memory_order_relaxed);
    Slot& s = slots_[tick % kRing];
    if (s.tick.load(std::memory_order_acquire) == tick &&
        s.count.fetch_add(1, std::memory_order_acq_rel) + 1 == kJoints)
      s.complete_ns.store(monotonic_ns(), std::memory_order_release);
    return;
  }
  SpinGuard g(lock_);
  const auto k = tick_.load(std::memory_order_relaxed);
  if (tick != k || have_[j] == k + 1) return;  // old, or a duplicate of a re-sent tick
  have_[j] = k + 1;
  u_[j] = u;
  for (const auto h : have_)
    if (h != k + 1) return;
  step_and_publish_locked(k + 1);
}

void Plant::step_and_publish_locked(std::uint64_t next) {
  for (std::size_t j = 0; j < kJoints; ++j) {
    dq_[j] += kDt * (u_[j] - kKd * dq_[j]);
    q_[j] += kDt * dq_[j];
  }
  tick_.store(next, std::memory_order_release);
  if (next == cfg_.warmup) window_start_ns_.store(monotonic_ns(), std::memory_order_release);
  if (next == cfg_.warmup + cfg_.ticks) {
    window_end_ns_.store(monotonic_ns(), std::memory_order_release);
    return;
  }
  transport_->publish(next, q_);
}

std::string Plant::run(const std::function<bool()>& stop) {
  return cfg_.mode == "realtime" ? run_realtime(stop) : run_lockstep(stop);
}

std::string Plant::run_lockstep(const std::function<bool()>& stop) {
  {
    SpinGuard g(lock_);
    if (cfg_.warmup == 0) window_start_ns_.store(monotonic_ns());  // measured from tick 0
    transport_->publish(0, q_);
  }
  std::uint64_t last = 0;
  std::int64_t last_change = monotonic_ns();
  while (window_end_ns_.load(std::memory_order_acquire) == 0 && !stop()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const auto k = tick_.load(std::memory_order_acquire);
    const auto now = monotonic_ns();
    if (k != last) {
      last = k;
      last_change = now;
    } else if (now - last_change > static_cast<std::int64_t>(cfg_.resend_ms) * 1000000) {
      SpinGuard g(lock_);
      if (tick_.load(std::memory_order_relaxed) == k) {
        ++resends_;
        transport_->publish(k, q_);
      }
      last_change = now;
    }
  }
  const auto t0 = window_start_ns_.load();
  const auto t1 = window_end_ns_.load();
  if (t1 == 0) return "RESULT error=stopped-before-the-end";
  const double wall = static_cast<double>(t1 - t0) * 1e-9;
  char line[256];
  std::snprintf(line, sizeof line,
                "RESULT mode=lockstep ticks=%llu wall_s=%.6f ticks_per_s=%.1f resends=%llu",
                static_cast<unsigned long long>(cfg_.ticks), wall,
                static_cast<double>(cfg_.ticks) / wall, static_cast<unsigned long long>(resends_));
  return line;
}

std::string Plant::run_realtime(const std::function<bool()>& stop) {
  const auto period = static_cast<std::int64_t>(std::llround(1e9 / cfg_.rate_hz));
  const std::uint64_t total = cfg_.warmup + cfg_.ticks;
  std::uint64_t on_time = 0, incomplete = 0, overruns = 0;
  auto retire = [&](std::uint64_t k) {
    Slot& s = slots_[k % kRing];
    if (s.tick.load() != k || k < cfg_.warmup) return;
    const auto done = s.complete_ns.load(std::memory_order_acquire);
    if (s.count.load() >= kJoints && done > 0)
      latencies_ns_.push_back(done - s.publish_ns.load());
    else
      ++incomplete;
  };
  std::int64_t next = monotonic_ns();
  std::uint64_t k = 0;
  for (; k < total && !stop(); ++k) {
    if (k >= kRing) retire(k - kRing);
    Slot& s = slots_[k % kRing];
    s.tick.store(~0ull, std::memory_order_release);
    s.count.store(0);
    s.complete_ns.store(0);
    s.publish_ns.store(monotonic_ns());
    s.tick.store(k, std::memory_order_release);
    transport_->publish(k, q_);
    next += period;
    sleep_until(next);
    if (k >= cfg_.warmup && s.count.load(std::memory_order_acquire) >= kJoints) ++on_time;
    for (std::size_t j = 0; j < kJoints; ++j) {
      const double u = latest_u_[j].load(std::memory_order_relaxed);
      dq_[j] += kDt * (u - kKd * dq_[j]);
      q_[j] += kDt * dq_[j];
    }
    const auto now = monotonic_ns();
    if (now > next + period) {
      ++overruns;
      next = now;  // no burst of catch-up ticks
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // late commands of the last ticks
  for (std::uint64_t r = k > kRing ? k - kRing : 0; r < k; ++r) retire(r);
  std::sort(latencies_ns_.begin(), latencies_ns_.end());
  const std::uint64_t measured = k > cfg_.warmup ? k - cfg_.warmup : 0;
  char line[384];
  std::snprintf(
      line, sizeof line,
      "RESULT mode=realtime ticks=%llu on_time=%llu on_time_pct=%.3f incomplete=%llu "
      "overruns=%llu latency_p50_us=%.1f latency_p99_us=%.1f latency_max_us=%.1f",
      static_cast<unsigned long long>(measured), static_cast<unsigned long long>(on_time),
      measured ? 100.0 * static_cast<double>(on_time) / static_cast<double>(measured) : 0.0,
      static_cast<unsigned long long>(incomplete), static_cast<unsigned long long>(overruns),
      static_cast<double>(percentile(latencies_ns_, 50)) * 1e-3,
      static_cast<double>(percentile(latencies_ns_, 99)) * 1e-3,
      latencies_ns_.empty() ? 0.0 : static_cast<double>(latencies_ns_.back()) * 1e-3);
  return line;
}

}  // namespace bolter::bench::loop
