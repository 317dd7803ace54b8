#pragma once
// Command authority: which operator station may command the arm. One station at a time holds
// it; goals from any other station are refused (the emergency stop is not a goal and never
// asks: planner.hpp, services/planner). No DDS: the planner service feeds it the messages of
// bolter/authority_request and bolter/goal, and publishes its state on bolter/authority_state.
//
// Rules, decided at the planner's tick t (the tick of the last setpoints computed):
//   REQUEST    granted when nobody holds authority, when the station holds it already (a
//              refresh), or when the holder's hold lapsed; refused while another station holds it.
//   RELEASE    by the holder: nobody holds it from t on. By any other station: refused.
//   KEEPALIVE  by the holder: refreshes its hold (no decision published). By another: refused.
//   a goal     from the holder: allowed, refreshes its hold. When nobody holds authority: the
//              station is granted it implicitly with the goal (single-console use, scenario
//              files and the launcher's scripted goals need no request). From another station
//              while it is held: refused, "station 'b' has no command authority; 'a' holds it".
// Lapse: the hold refreshed last at tick L lapses at tick L + N (N = timeout_ticks), i.e. a
// station that is silent for N ticks has lost it at the N-th; the tick that observes it (tick(),
// or the next request or goal) publishes AUTHORITY_LAPSED.
//
// One clock for lockstep and real time: ticks. N = round(timeout_s / Ts), at least 1. In a
// lockstep run the plant's ticks are simulated time, so every decision depends on the order of
// samples and the ticks they arrive at, never on the wall clock (a paused plant never lapses a
// hold); in a real-time run the plant ticks at Ts on the wall clock, so N ticks are timeout_s.
// Per station, a request id at or below the highest one already taken is ignored (re-sends).
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace bolter::planner {

enum class AuthorityAction { kRequest, kRelease, kKeepAlive };

enum class AuthorityDecision {
  kNone,      // no decision yet
  kGranted,   // station holds authority from tick (explicitly, or implicitly with a goal)
  kRefused,   // station's request, release or keep-alive refused; reason says why
  kReleased,  // the holder released it: nobody holds it
  kLapsed,    // the holder's keep-alive lapsed: nobody holds it
};

// The newest decision: what bolter/authority_state carries besides the holder.
struct AuthorityEvent {
  AuthorityDecision decision = AuthorityDecision::kNone;
  std::string station;           // who asked (lapsed: the former holder)
  std::uint64_t request_id = 0;  // the request answered (0: a goal's implicit grant, a lapse)
  std::uint64_t tick = 0;        // when it was decided
  std::string reason;
};

// A goal's verdict: allowed or not (reason), and whether it granted authority implicitly.
struct GoalAuthority {
  bool allowed = false;
  bool granted = false;  // implicit grant: the state changed (publish it)
  std::string reason;    // when refused
};

class CommandAuthority {
 public:
  // timeout_ticks >= 1 (throws std::invalid_argument otherwise).
  explicit CommandAuthority(std::uint64_t timeout_ticks);
  // N = round(timeout_s / ts), at least 1; throws std::invalid_argument unless both are > 0.
  static std::uint64_t timeout_ticks_of(double timeout_s, double ts);

  // A request from `station` at tick t. True when a decision was made (last() holds it); false
  // for a duplicate request id or the holder's keep-alive (nothing to publish).
  bool request(const std::string& station, AuthorityAction action, std::uint64_t request_id,
               std::uint64_t t);
  // May `station`'s goal (goal_id, for the reason) run? Decided at tick t.
  GoalAuthority goal(const std::string& station, std::uint64_t goal_id, std::uint64_t t);
  // Once per tick: true when the holder's hold lapsed at t (last() says so). No allocation, a
  // lapse included (station names up to 64 characters).
  bool tick(std::uint64_t t);

  const std::string& holder() const { return holder_; }  // empty: nobody
  bool held() const { return !holder_.empty(); }
  std::uint64_t since_tick() const { return since_; }          // tick the holder was granted it
  std::uint64_t refreshed_tick() const { return refreshed_; }  // its last keep-alive, goal or grant
  std::uint64_t timeout_ticks() const { return timeout_; }
  const AuthorityEvent& last() const { return last_; }

 private:
  bool expire(std::uint64_t t);
  void decide(AuthorityDecision d, const std::string& station, std::uint64_t id, std::uint64_t t,
              const std::string& reason);
  static constexpr std::size_t kNameCapacity = 64;
  static constexpr std::size_t kReasonCapacity = 256;
  std::string held_by() const;  // "'a' holds it" / "nobody holds it"

  std::uint64_t timeout_;
  std::string holder_;
  std::uint64_t since_ = 0;
  std::uint64_t refreshed_ = 0;
  AuthorityEvent last_;
  std::map<std::string, std::uint64_t> last_request_id_;  // per station
};

std::string_view to_string(AuthorityAction a);    // "request", "release", "keepalive"
std::string_view to_string(AuthorityDecision d);  // "none", "granted", ...

}  // namespace bolter::planner
