// bolter-bridge-probe: the other side of bridge.readers_only_while_subscribed_* (run as its own
// DDS process by bridge_readers_test.py). A writer on bolter/plant_status (the catalogue's
// QoS) that writes a sample every 50 ms, a writer of bolter/authority_state (transient-local)
// that writes one sample at start and no more, and a reader of bolter/heartbeat. It prints, on
// stdout, "matched N" at start and whenever the number of readers matched with its plant_status
// writer changes, and "heard SERVICE" once for each service whose heartbeat it receives; it runs
// until SIGTERM.
#include <fmt/format.h>

#include <bolter/transport/transport.hpp>

#include <chrono>
#include <cstdint>
#include <iostream>
#include <mutex>
#include <set>
#include <string>

namespace bt = bolter::transport;
using namespace std::chrono_literals;

namespace {

int run(const bt::ParticipantOptions& popts) {
  bt::ShutdownSignal shutdown;
  std::mutex out_mutex;
  const auto say = [&](const std::string& line) {
    const std::lock_guard lock(out_mutex);
    std::cout << line << std::endl;
  };
  auto participant = bt::Participant::create(popts);
  std::set<std::string> heard;
  auto heartbeats = participant.create_reader<bolter::msg::Heartbeat>(
      "bolter/heartbeat", {.on_sample = [&](const bolter::msg::Heartbeat& h) {
        const std::string service = h.service().to_string();
        if (heard.insert(service).second) say(fmt::format("heard {}", service));
      }});
  say("matched 0");
  auto writer = participant.create_writer<bolter::msg::PlantStatus>(
      "bolter/plant_status", bt::WriterOptions{.on_status = [&](const bt::StatusEvent& e) {
        if (e.kind == bt::StatusKind::kMatchedChanged)
          say(fmt::format("matched {}", e.status.matched));
      }});
  auto authority = participant.create_writer<bolter::msg::AuthorityState>("bolter/authority_state");
  bolter::msg::AuthorityState state;
  state.holder("probe-station");
  state.reason("written once, at the probe's start");
  authority.write(state);
  bolter::msg::PlantStatus sample;
  sample.joint(3);
  for (std::uint64_t seq = 1; !shutdown.wait_for(50ms); ++seq) {
    sample.header().seq(seq);
    writer.write(sample);
  }
  return 0;
}

}  // namespace

// bolter-bridge-probe --dds-vendor fast|cyclone
int main(int argc, char** argv) {
  try {
    if (argc != 3 || std::string(argv[1]) != "--dds-vendor")
      throw bt::Error("usage: bolter-bridge-probe --dds-vendor fast|cyclone");
    bt::ParticipantOptions popts;
    popts.name = "bridge_probe";
    popts.vendor = bt::parse_vendor(argv[2]);
    return run(popts);
  } catch (const std::exception& e) {
    std::cerr << "bolter-bridge-probe: " << e.what() << std::endl;
    return 1;
  }
}
