// bolter-transport-demo: a publisher and a subscriber of bolter/joint_state, on either vendor.
//
//   bolter-transport-demo --role pub --dds-vendor fast    --duration 2
//   bolter-transport-demo --role sub --dds-vendor cyclone --duration 3
//
// The publisher sends all six joints at --rate Hz once a reader is matched; the subscriber
// prints what arrives (one line per joint per second) and a summary. run-transport-demo.sh
// starts a Fast DDS publisher and a Cyclone DDS subscriber in a private network namespace.
#include <fmt/core.h>

#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

namespace {

using namespace std::chrono_literals;
namespace bt = bolter::transport;
using bolter::msg::JointState;

constexpr int kJoints = 6;
constexpr auto kDiscoveryTimeout = 10s;  // cross-vendor discovery takes ~1.1 s
// A writer may match a reader up to ~1 s before that reader (of the other vendor) has
// accepted the writer; best-effort samples sent in between are dropped. Give it that time.
constexpr auto kCrossVendorSettle = 1200ms;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

int publish(bt::Participant& participant, double duration_s, double rate_hz,
            const bt::ShutdownSignal& shutdown) {
  auto writer = participant.create_writer<JointState>("bolter/joint_state");
  fmt::print("pub[{}]: waiting for a subscriber\n", bt::to_string(participant.vendor()));
  if (!writer.wait_for_matched(1, kDiscoveryTimeout)) {
    fmt::print(stderr, "pub: no subscriber matched within {} s\n", kDiscoveryTimeout.count());
    return 1;
  }
  std::this_thread::sleep_for(kCrossVendorSettle);
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t seq = 0;
  for (auto next = start;
       std::chrono::steady_clock::now() - start < std::chrono::duration<double>(duration_s);
       next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period)) {
    if (shutdown.requested()) break;
    ++seq;
    const double t = std::chrono::duration<double>(next - start).count();
    for (int j = 1; j <= kJoints; ++j) {
      JointState s;
      s.joint(static_cast<std::uint8_t>(j));
      s.header().seq(seq);
      s.header().stamp_ns(now_ns());
      s.header().tick(seq);
      s.position(0.1 * j + 0.05 * std::sin(t * j));  // m, a slow sine per joint
      s.velocity(0.05 * j * std::cos(t * j));
      s.pressure_a(10e6);
      s.pressure_b(5e6);
      writer.write(s);
    }
    std::this_thread::sleep_until(next);
  }
  fmt::print("pub[{}]: sent {} samples per joint\n", bt::to_string(participant.vendor()), seq);
  return 0;
}

int subscribe(bt::Participant& participant, double duration_s, const bt::ShutdownSignal& shutdown) {
  std::mutex mutex;
  std::array<std::uint64_t, kJoints> count{};
  std::array<JointState, kJoints> last{};
  auto reader = participant.create_reader<JointState>("bolter/joint_state",
                                                      {.on_sample = [&](const JointState& s) {
                                                        if (s.joint() < 1 || s.joint() > kJoints)
                                                          return;
                                                        std::lock_guard lock(mutex);
                                                        ++count[s.joint() - 1];
                                                        last[s.joint() - 1] = s;
                                                      }});
  fmt::print("sub[{}]: listening on bolter/joint_state\n", bt::to_string(participant.vendor()));
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(duration_s));
  while (std::chrono::steady_clock::now() < end &&
         !shutdown.wait_for(std::min<std::chrono::steady_clock::duration>(
             1s, end - std::chrono::steady_clock::now()))) {
    std::lock_guard lock(mutex);
    for (int j = 0; j < kJoints; ++j)
      if (count[j] > 0)
        fmt::print("sub: joint {} seq {:5} position {:+.4f} m velocity {:+.4f} m/s ({} received)\n",
                   j + 1, last[j].header().seq(), last[j].position(), last[j].velocity(), count[j]);
  }
  std::uint64_t total = 0;
  for (auto c : count) total += c;
  fmt::print("sub[{}]: received {} samples\n", bt::to_string(participant.vendor()), total);
  return total > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bolter transport demo: JointState from a publisher to a subscriber"};
  bt::ParticipantOptions options;
  std::string role;
  double duration_s = 2.0;
  double rate_hz = 100.0;
  app.add_option("--role", role, "pub or sub")->required()->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--duration", duration_s, "seconds to run")->check(CLI::PositiveNumber);
  app.add_option("--rate", rate_hz, "publisher rate, Hz")->check(CLI::Range(1.0, 10000.0));
  bt::add_transport_options(app, options);
  CLI11_PARSE(app, argc, argv);

  try {
    bt::ShutdownSignal shutdown;
    options.name = "transport-demo-" + role;
    auto participant = bt::Participant::create(options);
    return role == "pub" ? publish(participant, duration_s, rate_hz, shutdown)
                         : subscribe(participant, duration_s, shutdown);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bolter-transport-demo: {}\n", e.what());
    return 1;
  }
}
