#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace bolter::transport {

// Counters of one writer or reader, as reported by the vendor.
struct EndpointStatus {
  int matched = 0;                       // remote endpoints currently matched
  std::uint64_t incompatible_qos = 0;    // total matches refused for incompatible QoS
  std::string last_incompatible_policy;  // e.g. "RELIABILITY"; empty if none (yet)
  std::uint64_t deadline_missed = 0;     // total deadline periods missed (all instances)
  std::uint64_t samples_lost = 0;        // readers: samples known to be lost (vendor-dependent)
};

enum class StatusKind { kMatchedChanged, kIncompatibleQos, kDeadlineMissed, kSampleLost };

struct StatusEvent {
  StatusKind kind;
  EndpointStatus status;  // snapshot taken after the change
};

// Called from a middleware thread; must not block and must not delete the endpoint.
using StatusCallback = std::function<void(const StatusEvent&)>;

}  // namespace bolter::transport
