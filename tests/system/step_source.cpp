// bolter-step-source: a test stand-in for the planner that commands a step on every joint, in
// the planner's place of the timing contract: on the first state of tick k it publishes the six
// setpoints of tick k+1, sp_k = x0 for k < --step-tick and x0 + amplitude from then on (the
// setpoint sequence of simulation::simulate_step with --step-tick 2). Stateless per tick, so a
// re-sent state re-publishes the same setpoints.
#include <fmt/format.h>

#include <array>
#include <atomic>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <iostream>
#include <limits>
#include <vector>

#include "bolter/services/joint_setup.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bs = bolter::services;
namespace bt = bolter::transport;
namespace msg = bolter::msg;
using namespace std::chrono_literals;

int main(int argc, char** argv) {
  CLI::App app{"bolter-step-source: step setpoints on every joint (system tests)"};
  bt::ParticipantOptions popts;
  bt::add_transport_options(app, popts);
  std::string params_file, pose;
  std::vector<double> amplitude = {0.1};
  std::uint64_t step_tick = 2;
  app.add_option("--params", params_file, "Parameter file")->required()->check(CLI::ExistingFile);
  app.add_option("--initial-pose", pose, "The emulator's initial pose (x0)");
  app.add_option("--amplitude", amplitude, "Step size, m (one value for all joints, or six)")
      ->delimiter(',');
  app.add_option("--step-tick", step_tick, "First setpoint tick at x0 + amplitude")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (amplitude.size() != 1 && amplitude.size() != 6) {
    std::cerr << "bolter-step-source: error: --amplitude takes 1 or 6 values" << std::endl;
    return 2;
  }
  try {
    bt::ShutdownSignal shutdown;
    const auto params = bolter::config::load_params(params_file);
    const auto x0 = bs::initial_positions(params, pose);
    std::array<double, 6> target{};
    for (size_t j = 0; j < 6; ++j) target[j] = x0[j] + amplitude[amplitude.size() == 1 ? 0 : j];
    popts.name = "step_source";
    auto p = bt::Participant::create(popts);
    auto writer = p.create_writer<msg::JointSetpoint>("bolter/setpoint");
    std::atomic<std::uint64_t> last{std::numeric_limits<std::uint64_t>::max()};
    std::uint64_t seq = 0;
    std::array<msg::JointSetpoint, 6> out;
    for (size_t j = 0; j < 6; ++j) out[j].joint(static_cast<std::uint8_t>(j + 1));
    auto reader = p.create_reader<msg::JointState>(
        "bolter/joint_state",
        bt::ReaderOptions<msg::JointState>{.on_sample = [&](const msg::JointState& s) {
          // Answer each tick once per arrival round of joint 1 (joint 1's repeat = a re-send).
          if (s.joint() != 1) return;
          const auto k1 = s.header().tick() + 1;
          for (size_t j = 0; j < 6; ++j) {
            out[j].header().seq(++seq);
            out[j].header().tick(k1);
            out[j].header().stamp_ns(s.header().stamp_ns());
            out[j].position(k1 >= step_tick ? target[j] : x0[j]);
            writer.write(out[j]);
          }
          last = k1;
        }});
    if (!bs::wait_until_ready("step_source",
                              {bs::requirement(reader, 1, "bolter/joint_state writers"),
                               bs::requirement(writer, 1, "bolter/setpoint readers")},
                              shutdown))
      return 0;
    shutdown.wait();
    std::cout << fmt::format("step_source: stopped after setpoint tick {}", last.load())
              << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "bolter-step-source: error: " << e.what() << std::endl;
    return 2;
  }
  return 0;
}
