#include "bolter/planner/authority.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <stdexcept>

namespace bolter::planner {

CommandAuthority::CommandAuthority(std::uint64_t timeout_ticks) : timeout_(timeout_ticks) {
  if (timeout_ticks < 1) throw std::invalid_argument("authority timeout must be >= 1 tick");
  // A lapse is found on the planner's per-tick path, which does not allocate: its event is
  // written into this capacity (station names are at most 64 characters on the wire).
  last_.station.reserve(kNameCapacity);
  last_.reason.reserve(kReasonCapacity);
}

std::uint64_t CommandAuthority::timeout_ticks_of(double timeout_s, double ts) {
  if (!(timeout_s > 0.0) || !(ts > 0.0) || !std::isfinite(timeout_s / ts)) {
    throw std::invalid_argument(
        fmt::format("authority timeout {} s at sample time {} s: both must be > 0", timeout_s, ts));
  }
  const double n = std::round(timeout_s / ts);
  return n < 1.0 ? 1 : static_cast<std::uint64_t>(n);
}

std::string CommandAuthority::held_by() const {
  return held() ? fmt::format("'{}' holds it", holder_) : std::string("nobody holds it");
}

void CommandAuthority::decide(AuthorityDecision d, const std::string& station, std::uint64_t id,
                              std::uint64_t t, const std::string& reason) {
  last_.decision = d;
  last_.station.assign(station);  // keeps the reserved capacity
  last_.request_id = id;
  last_.tick = t;
  last_.reason.assign(reason);
}

bool CommandAuthority::expire(std::uint64_t t) {
  if (!held() || t < refreshed_ + timeout_) return false;
  // In place, without allocating (see the constructor).
  last_.decision = AuthorityDecision::kLapsed;
  last_.station.assign(holder_);
  last_.request_id = 0;
  last_.tick = t;
  last_.reason.clear();
  fmt::format_to_n(std::back_inserter(last_.reason), kReasonCapacity,
                   "no keep-alive from '{}' for {} ticks (since tick {})", holder_, timeout_,
                   refreshed_);
  holder_.clear();
  return true;
}

bool CommandAuthority::tick(std::uint64_t t) { return expire(t); }

bool CommandAuthority::request(const std::string& station, AuthorityAction action,
                               std::uint64_t request_id, std::uint64_t t) {
  if (station.empty()) {
    expire(t);
    decide(AuthorityDecision::kRefused, station, request_id, t,
           "an authority request needs a station name");
    return true;
  }
  auto [it, inserted] = last_request_id_.try_emplace(station, 0);
  if (!inserted && request_id <= it->second) return false;
  it->second = request_id;
  const bool lapsed = expire(t);
  const std::string lapse_note =
      lapsed ? fmt::format(" (the hold of '{}' lapsed)", last_.station) : std::string();
  const bool mine = holder_ == station;
  switch (action) {
    case AuthorityAction::kRequest:
      if (mine) {
        refreshed_ = t;
        decide(
            AuthorityDecision::kGranted, station, request_id, t,
            fmt::format("'{}' holds command authority already (since tick {})", station, since_));
      } else if (!held()) {
        holder_ = station;
        since_ = refreshed_ = t;
        decide(AuthorityDecision::kGranted, station, request_id, t,
               fmt::format("granted to '{}'{}", station, lapse_note));
      } else {
        decide(AuthorityDecision::kRefused, station, request_id, t,
               fmt::format("station '{}' is refused command authority: {} (since tick {})", station,
                           held_by(), since_));
      }
      return true;
    case AuthorityAction::kRelease:
      if (mine) {
        holder_.clear();
        decide(AuthorityDecision::kReleased, station, request_id, t,
               fmt::format("released by '{}'", station));
      } else {
        decide(AuthorityDecision::kRefused, station, request_id, t,
               fmt::format("station '{}' cannot release command authority it does not hold: {}{}",
                           station, held_by(), lapse_note));
      }
      return true;
    case AuthorityAction::kKeepAlive:
      if (mine) {  // (a lapse just now would have made it not the holder's)
        refreshed_ = t;
        return false;  // nothing to publish
      }
      decide(AuthorityDecision::kRefused, station, request_id, t,
             fmt::format("keep-alive of station '{}' refused: it has no command authority; {}{}",
                         station, held_by(), lapse_note));
      return true;
  }
  decide(AuthorityDecision::kRefused, station, request_id, t,
         fmt::format("unknown authority action {}", static_cast<int>(action)));
  return true;
}

GoalAuthority CommandAuthority::goal(const std::string& station, std::uint64_t goal_id,
                                     std::uint64_t t) {
  GoalAuthority v;
  v.granted = expire(t);  // a lapse changes the state too
  if (station.empty()) {
    v.reason = "a goal needs a source (its station's name): command authority is per station";
    return v;
  }
  if (holder_ == station) {
    refreshed_ = t;
    v.allowed = true;
    return v;
  }
  if (held()) {
    v.reason =
        fmt::format("station '{}' has no command authority; '{}' holds it", station, holder_);
    return v;
  }
  holder_ = station;
  since_ = refreshed_ = t;
  decide(AuthorityDecision::kGranted, station, 0, t,
         fmt::format("granted to '{}' with its goal {}: nobody held command authority", station,
                     goal_id));
  v.allowed = true;
  v.granted = true;
  return v;
}

std::string_view to_string(AuthorityAction a) {
  switch (a) {
    case AuthorityAction::kRequest:
      return "request";
    case AuthorityAction::kRelease:
      return "release";
    case AuthorityAction::kKeepAlive:
      return "keepalive";
  }
  return "?";
}

std::string_view to_string(AuthorityDecision d) {
  switch (d) {
    case AuthorityDecision::kNone:
      return "none";
    case AuthorityDecision::kGranted:
      return "granted";
    case AuthorityDecision::kRefused:
      return "refused";
    case AuthorityDecision::kReleased:
      return "released";
    case AuthorityDecision::kLapsed:
      return "lapsed";
  }
  return "?";
}

}  // namespace bolter::planner
