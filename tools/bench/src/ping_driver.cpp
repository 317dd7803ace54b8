#include "ping_driver.hpp"

#include <ctime>
#include <utility>

namespace bolter::bench {

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

PingDriver::PingDriver(std::size_t warmup, std::size_t round_trips, Send send)
    : warmup_(warmup), total_(warmup + round_trips), send_(std::move(send)) {
  rtt_ns_.reserve(round_trips);
}

void PingDriver::send_claimed(std::uint64_t seq) {
  // The echo of `seq` cannot arrive before the write below, so storing the time first is safe.
  sent_at_ns_.store(monotonic_ns(), std::memory_order_release);
  send_(seq);
}

void PingDriver::on_echo(std::uint64_t seq) noexcept {
  if (seq == 0) {
    return;
  }
  const std::int64_t now = monotonic_ns();
  const std::size_t n = answered_.load(std::memory_order_relaxed) + 1;
  const std::uint64_t next = n >= total_ ? 0 : seq + 1;
  std::uint64_t expected = seq;
  // Claiming the awaited sequence number makes this thread the only one that may send the next.
  if (!expect_.compare_exchange_strong(expected, next, std::memory_order_acq_rel)) {
    return;  // echo of a superseded ping (resent meanwhile) or after the end
  }
  if (n > warmup_) {
    rtt_ns_.push_back(now - sent_at_ns_.load(std::memory_order_acquire));
  }
  answered_.store(n, std::memory_order_release);
  if (next == 0) {
    const std::lock_guard lock(done_mutex_);
    done_ = true;
    done_cv_.notify_all();
    return;
  }
  try {
    send_claimed(next);
  } catch (...) {
    // A failing write is a lost ping: the main thread's resend recovers or the deadline ends it.
  }
}

bool PingDriver::run(std::chrono::milliseconds resend_after,
                     std::chrono::steady_clock::time_point deadline) {
  std::uint64_t seen = 1;
  expect_.store(seen, std::memory_order_release);
  send_claimed(seen);
  std::unique_lock lock(done_mutex_);
  while (!done_) {
    const auto wake = std::min(std::chrono::steady_clock::now() + resend_after, deadline);
    if (done_cv_.wait_until(lock, wake, [this] { return done_; })) {
      break;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      break;
    }
    std::uint64_t current = expect_.load(std::memory_order_acquire);
    if (current == seen) {
      // No echo for a whole interval: give up on `seen` and send a fresh sequence number.
      if (expect_.compare_exchange_strong(current, seen + 1, std::memory_order_acq_rel)) {
        ++resends_;
        if (answered_.load(std::memory_order_acquire) >= warmup_) {
          ++measured_resends_;
        }
        lock.unlock();
        send_claimed(seen + 1);
        lock.lock();
        current = seen + 1;
      }
    }
    seen = current;
  }
  if (!done_) {
    expect_.store(0, std::memory_order_release);  // later echoes are ignored
  }
  return done_;
}

PingOutcome PingDriver::finish() {
  PingOutcome out;
  out.completed = done_;
  out.resends = resends_;
  out.measured_resends = measured_resends_;
  out.rtt_ns = std::move(rtt_ns_);
  return out;
}

}  // namespace bolter::bench
