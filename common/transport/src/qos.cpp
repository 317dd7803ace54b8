#include <bolter/transport/error.hpp>
#include <bolter/transport/qos.hpp>

#include <array>

namespace bolter::transport {
namespace {

using std::chrono::milliseconds;

// See qos.hpp for why each profile is what it is.
const std::array<QosProfile, 5>& profiles() {
  static const std::array<QosProfile, 5> table = {{
      {"control", Reliability::kBestEffort, Durability::kVolatile, History::kKeepLast, 1,
       milliseconds(3)},
      {"command", Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 1,
       std::nullopt},
      {"goal", Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 8,
       std::nullopt},
      {"status", Reliability::kReliable, Durability::kVolatile, History::kKeepLast, 8,
       std::nullopt},
      {"event", Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 256,
       std::nullopt},
  }};
  return table;
}

}  // namespace

QosProfile QosProfile::with_deadline(std::optional<std::chrono::nanoseconds> period) const {
  QosProfile q = *this;
  q.deadline = period;
  return q;
}
QosProfile QosProfile::with_depth(std::int32_t keep_last_depth) const {
  QosProfile q = *this;
  q.history = History::kKeepLast;
  q.depth = keep_last_depth;
  return q;
}
QosProfile QosProfile::with_reliability(Reliability r) const {
  QosProfile q = *this;
  q.reliability = r;
  return q;
}
QosProfile QosProfile::with_durability(Durability d) const {
  QosProfile q = *this;
  q.durability = d;
  return q;
}

const QosProfile& qos_profile(std::string_view name) {
  for (const QosProfile& p : profiles())
    if (p.name == name) return p;
  std::string known;
  for (const QosProfile& p : profiles()) known += (known.empty() ? "" : ", ") + p.name;
  throw Error("unknown QoS profile '" + std::string(name) + "' (known: " + known + ")");
}

std::span<const QosProfile> qos_profiles() { return profiles(); }

void validate(const QosProfile& p) {
  if (p.history == History::kKeepLast && p.depth < 1)
    throw Error("QoS profile '" + p.name + "': keep-last depth must be >= 1, got " +
                std::to_string(p.depth));
  if (p.deadline && p.deadline->count() <= 0)
    throw Error("QoS profile '" + p.name + "': deadline must be positive, got " +
                std::to_string(p.deadline->count()) + " ns");
}

}  // namespace bolter::transport
