#pragma once
// The request bookkeeping of one target of bolter/parameter_change (a joint's controller, or one
// joint of the shaper), without DDS: the protocol of idl/bolter.idl's ParameterChange answers,
// kept the same for both services.
//
//   - a sender re-sends a request until it is answered: each request id is judged once
//     (judge());
//   - an accepted request is staged for the loop, answered CHANGE_PENDING; one staged before it
//     that had not yet taken effect is superseded, answered CHANGE_REFUSED (stage(),
//     superseded_reason());
//   - once the loop took a staged request over, it is answered CHANGE_ACCEPTED exactly once
//     (adopted()).
//
// The service itself judges the change (parameter_change.hpp), hands it to its loop and writes
// the answers; this class only says which request each answer is for.
#include <cstdint>
#include <string>

namespace bolter::services {

class ChangeBook {
 public:
  // True when request `id` is to be judged: not the request judged last (a re-send of it).
  // Request id 0 (a sender that numbers nothing) is judged every time.
  bool judge(std::uint64_t id);
  // `id` was accepted and staged; `replaced` says whether the loop still held a staged one (the
  // loop's word: it may have taken the last one over since adopted() was called). Returns the
  // request replaced before it took effect (to be answered CHANGE_REFUSED with
  // superseded_reason(id)), 0 when none.
  std::uint64_t stage(std::uint64_t id, bool replaced);
  // The staged request not yet taken over (0: none).
  std::uint64_t pending() const { return pending_; }
  // The loop reports `applied_id` as the request last taken over (0: none yet). Returns it the
  // first time it is reported (to be answered CHANGE_ACCEPTED), 0 afterwards.
  std::uint64_t adopted(std::uint64_t applied_id);
  // The reason answered for a request superseded by `by`.
  static std::string superseded_reason(std::uint64_t by);

 private:
  std::uint64_t last_judged_ = 0;
  std::uint64_t pending_ = 0;
  std::uint64_t last_adopted_ = 0;
};

}  // namespace bolter::services
