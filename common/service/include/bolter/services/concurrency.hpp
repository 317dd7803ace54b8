#pragma once
// Two tiny primitives for handing data between a middleware callback (the hot path) and a
// service's main thread without blocking the hot path:
//
//  SeqLockBox<T>  one writer publishes a trivially copyable T; any reader copies a consistent
//                 snapshot, retrying if it raced with a write. The payload is stored as relaxed
//                 atomic words, so there is no data race in the C++ sense.
//  SpinFlag       mutual exclusion for the rare case where the main thread must touch hot-path
//                 state (re-sends, lockstep timeouts, pacing). In steady state only the callback
//                 takes it, uncontended: one atomic exchange, never a system call.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <type_traits>

namespace bolter::services {

template <class T>
class SeqLockBox {
  static_assert(std::is_trivially_copyable_v<T>, "SeqLockBox needs a trivially copyable type");
  static constexpr std::size_t kWords =
      (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

 public:
  void store(const T& value) noexcept {
    std::array<std::uint64_t, kWords> w{};
    std::memcpy(w.data(), static_cast<const void*>(&value), sizeof(T));
    const auto s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(w[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }
  // False before the first store.
  bool load(T& out) const noexcept {
    std::array<std::uint64_t, kWords> w{};
    for (;;) {
      const auto s0 = seq_.load(std::memory_order_acquire);
      if (s0 & 1u) {
        std::this_thread::yield();
        continue;
      }
      for (std::size_t i = 0; i < kWords; ++i) w[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) != s0) continue;
      if (s0 == 0) return false;
      std::memcpy(static_cast<void*>(&out), w.data(), sizeof(T));
      return true;
    }
  }
  std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

class SpinFlag {
 public:
  void lock() noexcept {
    while (flag_.exchange(true, std::memory_order_acquire))
      while (flag_.load(std::memory_order_relaxed)) std::this_thread::yield();
  }
  bool try_lock() noexcept { return !flag_.exchange(true, std::memory_order_acquire); }
  void unlock() noexcept { flag_.store(false, std::memory_order_release); }

 private:
  std::atomic<bool> flag_{false};
};

}  // namespace bolter::services
