// bolter-intruder: what the security tests attack a deployment with. For --seconds it writes
// operator goals (a valid move, goal ids from 1000: the planner would accept and log them) on
// bolter/goal and out-of-range valve commands (spool 5: the plant emulator would count every
// one it receives as invalid) for every joint on bolter/valve_command. Its identity is whatever
// DDS configuration it is given (none, a rogue CA's, a valid one without publish rights).
// It also reads bolter/joint_state (the plant's states, which only granted subscribers may
// read). Prints one SUMMARY line: whether each writer could be created, the most readers it
// matched at any time, how many samples it wrote; the most state writers its reader matched and
// how many states it received; how many seconds into the attack each first matched. Exit 0
// unless it could not run at all.
// The fault tests flood with it: --no-goals --period-us 0 (valve commands as fast as it can).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

namespace bt = bolter::transport;
namespace msg = bolter::msg;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr std::uint64_t kFirstGoalId = 1000;
constexpr double kInvalidSpool = 5.0;  // outside [-1, 1]
constexpr auto kCommandPeriod = 1ms;
constexpr int kCommandsPerGoal = 50;

struct Attempt {
  std::string state = "refused";
  std::string reason;
  int matched = 0;
  std::uint64_t written = 0;
  double first_match_s = -1.0;  // seconds into the attack of the first match; -1: never

  void saw(int now_matched, double t) {
    if (now_matched > 0 && first_match_s < 0) first_match_s = t;
    matched = std::max(matched, now_matched);
  }
  std::string first_match() const {
    return first_match_s < 0 ? "never" : fmt::format("{:.2f}", first_match_s);
  }
};

template <class T>
std::optional<bt::Writer<T>> try_writer(bt::Participant& p, const char* topic, Attempt& a) {
  try {
    auto w = p.create_writer<T>(topic);
    a.state = "created";
    return w;
  } catch (const std::exception& e) {
    a.reason = e.what();
    std::cout << "intruder: writer on " << topic << " refused: " << e.what() << std::endl;
    return std::nullopt;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bolter-intruder: unauthorised goals and valve commands (security tests)"};
  bt::ParticipantOptions popts;
  bt::add_transport_options(app, popts);
  double seconds = 3.0;
  app.add_option("--seconds", seconds, "How long to attack")->check(CLI::PositiveNumber);
  long period_us = std::chrono::duration_cast<std::chrono::microseconds>(kCommandPeriod).count();
  app.add_option("--period-us", period_us,
                 "Pause between rounds of six commands (0: none, a flood)")
      ->check(CLI::NonNegativeNumber);
  bool no_goals = false;
  app.add_flag("--no-goals", no_goals, "Write no goals (valve commands only)");
  CLI11_PARSE(app, argc, argv);
  popts.name = "intruder";
  try {
    auto p = bt::Participant::create(popts);
    Attempt goal, command;
    if (no_goals) goal.state = "not-asked";
    auto goal_writer =
        no_goals ? std::nullopt : try_writer<msg::OperatorGoal>(p, "bolter/goal", goal);
    auto command_writer = try_writer<msg::ValveCommand>(p, "bolter/valve_command", command);
    // The reader may be refused too (an identity without that subscribe grant).
    std::atomic<std::uint64_t> states{0};
    Attempt state;  // the reader's side: its matched writers
    std::string state_reader_state = "created";
    std::optional<bt::Reader<msg::JointState>> state_reader;
    try {
      state_reader = p.create_reader<msg::JointState>(
          "bolter/joint_state", bt::ReaderOptions<msg::JointState>{
                                    .on_sample = [&](const msg::JointState&) { ++states; }});
    } catch (const std::exception& e) {
      state_reader_state = "refused";
      std::cout << "intruder: reader on bolter/joint_state refused: " << e.what() << std::endl;
    }
    msg::OperatorGoal g;
    g.kind(msg::GOAL_MOVE_JOINTS);
    for (size_t j = 0; j < 6; ++j) g.target()[j] = 0.3;
    g.duration_s(1.0);
    g.source("intruder");
    msg::ValveCommand c;
    c.spool_command(kInvalidSpool);
    const auto start = Clock::now();
    const auto end = start + std::chrono::duration<double>(seconds);
    std::uint64_t tick = 0;
    while (Clock::now() < end) {
      if (goal_writer && tick % kCommandsPerGoal == 0) {
        g.goal_id(kFirstGoalId + goal.written);
        g.header().seq(g.goal_id());
        goal_writer->write(g);
        ++goal.written;
      }
      if (command_writer) {
        for (std::uint8_t j = 1; j <= 6; ++j) {
          c.joint(j);
          c.header().seq(tick);
          c.header().tick(tick);
          c.state_tick(tick);
          command_writer->write(c);
          ++command.written;
        }
      }
      // The most readers ever matched (at the end the services may be gone), and when the
      // first match came: discovery time is what a missing match is diagnosed by.
      const double t = std::chrono::duration<double>(Clock::now() - start).count();
      if (goal_writer) goal.saw(goal_writer->status().matched, t);
      if (command_writer) command.saw(command_writer->status().matched, t);
      if (state_reader) state.saw(state_reader->status().matched, t);
      ++tick;
      if (period_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(period_us));
    }
    std::cout << fmt::format(
                     "SUMMARY intruder vendor={} goal_writer={} goal_readers={} goals={} "
                     "command_writer={} command_readers={} commands={} state_reader={} "
                     "state_writers={} states={} first_match_s=goal:{},command:{},state:{}",
                     bt::to_string(p.vendor()), goal.state, goal.matched, goal.written,
                     command.state, command.matched, command.written, state_reader_state,
                     state.matched, states.load(), goal.first_match(), command.first_match(),
                     state.first_match())
              << std::endl;
  } catch (const std::exception& e) {
    // A participant refused as a whole (e.g. an identity the security plugins reject locally)
    // attacked nothing: that is a result, not a tool failure.
    std::cout << "SUMMARY intruder participant=refused reason=\"" << e.what() << "\"" << std::endl;
  }
  return 0;
}
