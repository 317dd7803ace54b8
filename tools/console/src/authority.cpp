// The console's part of command authority (common/planner authority.hpp): requesting and
// releasing it, showing who holds it, and keeping this console's hold alive.
#include <fmt/format.h>

#include <bolter/msgs.hpp>
#include <iostream>

#include "session.hpp"

namespace bolter::console_cli {

using namespace std::chrono_literals;

namespace {

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

const char* decision_name(msg::AuthorityDecision d) {
  switch (d) {
    case msg::AUTHORITY_NO_DECISION:
      return "none";
    case msg::AUTHORITY_GRANTED:
      return "granted";
    case msg::AUTHORITY_REFUSED:
      return "refused";
    case msg::AUTHORITY_RELEASED:
      return "released";
    case msg::AUTHORITY_LAPSED:
      return "lapsed";
  }
  return "?";
}

}  // namespace

std::uint64_t Session::send_authority(msg::AuthorityAction action) {
  const std::uint64_t id = ++authority_id_;
  msg::AuthorityRequest r;
  r.station(source_);
  r.action(action);
  r.request_id(id);
  std::lock_guard lock(authority_write_m_);
  r.header().seq(++authority_seq_);
  r.header().stamp_ns(realtime_ns());
  authority_writer_.write(r);
  return id;
}

std::optional<msg::AuthorityState> Session::await_authority(msg::AuthorityAction action,
                                                            std::uint64_t id, double timeout_s) {
  const Clock::time_point deadline = Clock::now() + seconds(timeout_s);
  std::unique_lock lock(seen_.m);
  const auto key = std::make_pair(source_, id);
  while (Clock::now() < deadline) {
    if (seen_.cv.wait_until(lock, std::min(deadline, Clock::now() + 500ms),
                            [&] { return seen_.authority_answers.contains(key); }))
      return seen_.authority_answers.at(key);
    // The topic is volatile: a request written before the planner's reader matched is lost.
    // The same id again (the planner acts on an id once).
    lock.unlock();
    msg::AuthorityRequest r;
    r.station(source_);
    r.action(action);
    r.request_id(id);
    {
      std::lock_guard w(authority_write_m_);
      r.header().seq(++authority_seq_);
      r.header().stamp_ns(realtime_ns());
      authority_writer_.write(r);
    }
    lock.lock();
  }
  return std::nullopt;
}

std::string Session::describe_authority() const {
  if (!seen_.authority) return "command authority: unknown (no bolter/authority_state heard)";
  const msg::AuthorityState& a = *seen_.authority;
  std::string out =
      a.holder().size() == 0
          ? std::string("command authority: nobody holds it")
          : fmt::format("command authority: '{}' holds it since tick {}{}", a.holder().to_string(),
                        a.since_tick(), a.holder().to_string() == source_ ? " (this console)" : "");
  out += fmt::format(" (lapses after {:g} s = {} ticks without a keep-alive)", a.timeout_s(),
                     a.timeout_ticks());
  if (a.decision() != msg::AUTHORITY_NO_DECISION) {
    out += fmt::format("; last decision at tick {}: {} '{}': {}", a.header().tick(),
                       decision_name(a.decision()), a.decision_station().to_string(),
                       a.reason().to_string());
  }
  return out;
}

int Session::authority(bc::AuthorityOp op) {
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(opt_.timeout_s));
  if (!authority_reader_.wait_for_matched(1, timeout) ||
      (op != bc::AuthorityOp::kStatus && !authority_writer_.wait_for_matched(1, timeout))) {
    std::cerr << fmt::format(
        "bolter-console: no planner matched bolter/authority_request and "
        "bolter/authority_state within {:g} s (is bolter-planner running with the same "
        "--dds-vendor/--dds-domain?)\n",
        opt_.timeout_s);
    return kExitNoAnswer;
  }
  if (op == bc::AuthorityOp::kStatus) {
    std::unique_lock lock(seen_.m);
    // Transient-local: the planner's state arrives soon after the match.
    seen_.cv.wait_for(lock, seconds(opt_.timeout_s), [&] { return seen_.authority.has_value(); });
    if (!seen_.authority) {
      std::cerr << fmt::format("bolter-console: no bolter/authority_state within {:g} s\n",
                               opt_.timeout_s);
      return kExitNoAnswer;
    }
    std::cout << describe_authority() << std::endl;
    return kExitOk;
  }
  const bool request = op == bc::AuthorityOp::kRequest;
  const msg::AuthorityAction action = request ? msg::AUTHORITY_REQUEST : msg::AUTHORITY_RELEASE;
  const std::uint64_t id = send_authority(action);
  const auto answer = await_authority(action, id, opt_.timeout_s);
  if (!answer) {
    std::cerr << fmt::format(
        "bolter-console: authority {}: no answer from the planner within {:g} s\n",
        request ? "request" : "release", opt_.timeout_s);
    return kExitNoAnswer;
  }
  if (answer->decision() == msg::AUTHORITY_REFUSED) {
    // Always printed (also with --quiet): this is why the console exits non-zero.
    std::cout << fmt::format("authority {} refused: {}", request ? "request" : "release",
                             answer->reason().to_string())
              << std::endl;
    return kExitRejected;
  }
  seen_.cv.notify_all();  // the keep-alive loop: a hold to keep (or not)
  say(request ? fmt::format("command authority granted to '{}' (keep-alive every {:g} s)", source_,
                            answer->timeout_s() / 5.0)
              : fmt::format("command authority released by '{}'", source_));
  return kExitOk;
}

void Session::keepalive_loop() {
  std::unique_lock lock(seen_.m);
  auto next = Clock::now();
  while (keepalive_run_) {
    const bool mine = seen_.authority && seen_.authority->holder().to_string() == source_;
    if (!mine) {
      seen_.cv.wait_for(lock, 200ms);
      next = Clock::now();  // the first keep-alive once a hold is seen: at once
      continue;
    }
    // A fifth of the timeout: four keep-alives may be lost before the hold lapses.
    const double period_s = std::max(0.01, seen_.authority->timeout_s() / 5.0);
    if (Clock::now() >= next) {
      lock.unlock();
      send_authority(msg::AUTHORITY_KEEPALIVE);
      lock.lock();
      next = Clock::now() + seconds(period_s);
    }
    seen_.cv.wait_until(lock, next);
  }
}

void Session::release_on_exit() {
  bool mine = false;
  {
    std::lock_guard lock(seen_.m);
    mine = seen_.authority && seen_.authority->holder().to_string() == source_;
  }
  // A goal of ours accepted may have granted authority implicitly, its state not yet here.
  if (!mine && !goal_accepted_) return;
  if (!authority_writer_.wait_for_matched(1, std::chrono::seconds(1))) return;
  const std::uint64_t id = send_authority(msg::AUTHORITY_RELEASE);
  const auto answer = await_authority(msg::AUTHORITY_RELEASE, id, std::min(2.0, opt_.timeout_s));
  if (!answer && mine) {
    std::cerr << fmt::format(
        "bolter-console: the planner did not answer the release of command authority; it "
        "lapses after its timeout\n");
  }
}

}  // namespace bolter::console_cli
