// Internal: the status counters and wake-ups every backend endpoint shares. Vendor listeners
// feed it; wait_for_matched / wait_for_data block on it.
#pragma once

#include <condition_variable>
#include <iterator>
#include <mutex>
#include <string>

#include <bolter/transport/status.hpp>

namespace bolter::transport::detail {

class StatusTracker {
 public:
  explicit StatusTracker(StatusCallback callback) : callback_(std::move(callback)) {}

  EndpointStatus snapshot() const {
    std::lock_guard lock(mutex_);
    return status_;
  }

  void matched(int current) {
    update(StatusKind::kMatchedChanged, [&](EndpointStatus& s) { s.matched = current; });
  }
  void incompatible_qos(std::uint64_t total, std::string policy) {
    update(StatusKind::kIncompatibleQos, [&](EndpointStatus& s) {
      s.incompatible_qos = total;
      s.last_incompatible_policy = std::move(policy);
    });
  }
  void deadline_missed(std::uint64_t total) {
    update(StatusKind::kDeadlineMissed, [&](EndpointStatus& s) { s.deadline_missed = total; });
  }
  void sample_lost(std::uint64_t total) {
    update(StatusKind::kSampleLost, [&](EndpointStatus& s) { s.samples_lost = total; });
  }

  template <class Rep, class Period>
  bool wait_for_matched(int count, std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return status_.matched >= count; });
  }

  // Data-available bookkeeping for polling readers (see take_pending()).
  void data_available() {
    {
      std::lock_guard lock(mutex_);
      data_pending_ = true;
    }
    changed_.notify_all();
  }
  // Called by take() before looking at the vendor's queue; `found` after.
  void clear_pending() {
    std::lock_guard lock(mutex_);
    data_pending_ = false;
  }
  void found_sample() {
    std::lock_guard lock(mutex_);
    data_pending_ = true;  // there may be more
  }
  template <class Rep, class Period>
  bool wait_for_data(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return data_pending_; });
  }

 private:
  template <class F>
  void update(StatusKind kind, F&& change) {
    EndpointStatus copy;
    {
      std::lock_guard lock(mutex_);
      change(status_);
      copy = status_;
    }
    changed_.notify_all();
    if (callback_) callback_(StatusEvent{kind, std::move(copy)});
  }

  StatusCallback callback_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  EndpointStatus status_;
  bool data_pending_ = false;
};

// DDS-specification names of the standard QoS policies (ids 1..22 are the same in both
// vendors; the backends name their vendor-specific higher ids themselves). 0 = not known.
inline std::string standard_policy_name(unsigned id) {
  static const char* const kNames[] = {"",
                                       "USER_DATA",
                                       "DURABILITY",
                                       "PRESENTATION",
                                       "DEADLINE",
                                       "LATENCY_BUDGET",
                                       "OWNERSHIP",
                                       "OWNERSHIP_STRENGTH",
                                       "LIVELINESS",
                                       "TIME_BASED_FILTER",
                                       "PARTITION",
                                       "RELIABILITY",
                                       "DESTINATION_ORDER",
                                       "HISTORY",
                                       "RESOURCE_LIMITS",
                                       "ENTITY_FACTORY",
                                       "WRITER_DATA_LIFECYCLE",
                                       "READER_DATA_LIFECYCLE",
                                       "TOPIC_DATA",
                                       "GROUP_DATA",
                                       "TRANSPORT_PRIORITY",
                                       "LIFESPAN",
                                       "DURABILITY_SERVICE"};
  if (id < std::size(kNames)) return kNames[id];
  return "policy id " + std::to_string(id);
}

}  // namespace bolter::transport::detail
