// bolter-goal-pair --role writer|reader [--seconds S]: one participant writing operator goals on
// bolter/goal every 20 ms, or reading them, for S seconds; prints
//   SUMMARY goal_pair role=R vendor=V matched=N samples=K
// (written or received). security_test.py cross_vendor runs a secured pair across vendors with
// the same two identities in both vendor assignments.
#include <fmt/format.h>

#include <atomic>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <iostream>
#include <thread>

namespace bt = bolter::transport;
namespace msg = bolter::msg;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {
constexpr auto kWritePeriod = 20ms;
}

int main(int argc, char** argv) {
  CLI::App app{"bolter-goal-pair: a goal writer or reader (security tests)"};
  bt::ParticipantOptions popts;
  bt::add_transport_options(app, popts);
  std::string role;
  double seconds = 5.0;
  app.add_option("--role", role, "writer | reader")
      ->required()
      ->check(CLI::IsMember({"writer", "reader"}));
  app.add_option("--seconds", seconds, "How long to run")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  popts.name = "goal_pair_" + role;
  try {
    auto p = bt::Participant::create(popts);
    std::atomic<std::uint64_t> samples{0};
    int matched = 0;
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    if (role == "writer") {
      auto w = p.create_writer<msg::OperatorGoal>("bolter/goal");
      msg::OperatorGoal g;
      g.kind(msg::GOAL_HOLD);
      while (Clock::now() < end) {
        g.goal_id(samples + 1);
        w.write(g);
        ++samples;
        std::this_thread::sleep_for(kWritePeriod);
      }
      matched = w.status().matched;
    } else {
      auto r = p.create_reader<msg::OperatorGoal>(
          "bolter/goal", bt::ReaderOptions<msg::OperatorGoal>{
                             .on_sample = [&](const msg::OperatorGoal&) { ++samples; }});
      while (Clock::now() < end) std::this_thread::sleep_for(kWritePeriod);
      matched = r.status().matched;
    }
    std::cout << fmt::format("SUMMARY goal_pair role={} vendor={} matched={} samples={}", role,
                             bt::to_string(p.vendor()), matched, samples.load())
              << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "bolter-goal-pair: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
