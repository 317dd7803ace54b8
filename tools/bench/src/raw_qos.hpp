// The QoS policies a raw-API row applies through the vendor's own calls: plain values copied
// from the project's named profile (so "same QoS" holds by construction), with no project code
// on the data path.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace bolter::bench {

struct RawQos {
  bool reliable = true;
  bool transient_local = false;
  bool keep_all = false;
  std::int32_t depth = 1;
  std::optional<std::int64_t> deadline_ns;
};

// The policies of transport profile `name` ("control", "command", ...).
RawQos raw_qos_for_profile(const std::string& name);

// The sample every ping sends: a JointState of joint 1 with plausible values (sizes are fixed,
// so the values do not change the cost).
inline constexpr std::uint8_t kPingJoint = 1;

}  // namespace bolter::bench
