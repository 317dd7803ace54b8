// The DDS side of the transport profile: announce ours, compare every other (the comparison
// itself is transport_profile.cpp, without DDS).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <map>
#include <mutex>

#include "bolter/services/service_runtime.hpp"

namespace bolter::services {
namespace {

Announcement from_message(const msg::TransportProfile& m) {
  Announcement a;
  a.process = m.process();
  a.host = m.host();
  a.pid = m.pid();
  a.profile = m.profile();
  a.digest = m.digest();
  a.settings.assign(m.settings().begin(), m.settings().end());
  return a;
}

std::string hostname() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return host;
}

}  // namespace

struct ProfileAnnouncer::State {
  std::mutex mutex;
  std::map<std::string, std::string> reported;  // peer (process, host, pid) -> digest judged
  std::map<std::string, bool> disagrees;
};

ProfileAnnouncer::ProfileAnnouncer(transport::Participant& participant, std::string process,
                                   const TransportProfile& profile)
    : ours_(announcement_of(profile, arm_qualified(participant, std::move(process)), hostname(),
                            static_cast<std::uint32_t>(::getpid()))),
      state_(std::make_shared<State>()) {
  writer_ = participant.create_writer<msg::TransportProfile>("bolter/transport_profile");
  // The callback runs on a middleware thread; it only reads ours_ (immutable) and state_.
  reader_ = participant.create_reader<msg::TransportProfile>(
      "bolter/transport_profile",
      {.on_sample = [this, state = state_](const msg::TransportProfile& m) {
        const Announcement theirs = from_message(m);
        if (theirs.process == ours_.process && theirs.pid == ours_.pid && theirs.host == ours_.host)
          return;  // our own
        const std::string peer = fmt::format("{}@{}:{}", theirs.process, theirs.host, theirs.pid);
        const std::scoped_lock lock(state->mutex);
        if (auto it = state->reported.find(peer);
            it != state->reported.end() && it->second == theirs.digest)
          return;  // judged already
        state->reported[peer] = theirs.digest;
        const auto diffs = compare(ours_, theirs);
        state->disagrees[peer] = !diffs.empty();
        if (diffs.empty()) {
          spdlog::info("transport profile '{}' ({}) agrees with {} on host {} (pid {})",
                       ours_.profile, ours_.digest, theirs.process, theirs.host, theirs.pid);
          return;
        }
        spdlog::error(
            "transport profile disagrees with {} on host {} (pid {}): its digest {}, ours {} "
            "(profile '{}'); {} setting(s) differ:",
            theirs.process, theirs.host, theirs.pid, theirs.digest, ours_.digest, ours_.profile,
            diffs.size());
        for (const auto& d : diffs)
          spdlog::error("transport profile mismatch: {}", describe(theirs, d));
      }});
  msg::TransportProfile m;
  m.process(ours_.process.substr(0, 64));
  m.header().seq(1);
  m.header().stamp_ns(realtime_ns());
  m.host(ours_.host.substr(0, 64));
  m.pid(ours_.pid);
  m.profile(ours_.profile.substr(0, 64));
  m.digest(ours_.digest);
  for (const auto& line : ours_.settings) m.settings().push_back(line);
  writer_.write(m);
}

int ProfileAnnouncer::disagreements() const {
  const std::scoped_lock lock(state_->mutex);
  int n = 0;
  for (const auto& [peer, differs] : state_->disagrees) n += differs ? 1 : 0;
  return n;
}

}  // namespace bolter::services
