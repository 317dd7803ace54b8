#include "raw_qos.hpp"

#include <bolter/transport/qos.hpp>

namespace bolter::bench {

RawQos raw_qos_for_profile(const std::string& name) {
  const auto& p = bolter::transport::qos_profile(name);
  RawQos q;
  q.reliable = p.reliability == bolter::transport::Reliability::kReliable;
  q.transient_local = p.durability == bolter::transport::Durability::kTransientLocal;
  q.keep_all = p.history == bolter::transport::History::kKeepAll;
  q.depth = p.depth;
  if (p.deadline) {
    q.deadline_ns = p.deadline->count();
  }
  return q;
}

}  // namespace bolter::bench
