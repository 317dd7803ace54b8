// One tick contract (common/service's tick_gate.hpp), three stages that apply it: the joint
// controller's core, the shaper's channel and the planner adapter. Each is fed the same broken
// tick sequence on purpose:
//   0, 1, 2   in order: each answered once
//   1         reordered (older than the last answered tick): rejected, counted stale
//   2         repeated (the emulator's re-send round): the same answer again, nothing computed
//   4         one tick skipped: answered, the skipped tick counted
// Expected values follow from the sequence alone (comments per check), not from a run.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "bolter/config/params.hpp"
#include "bolter/loop/controller_core.hpp"
#include "bolter/loop/shaper_channel.hpp"
#include "bolter/planner_service/planner_adapter.hpp"
#include "bolter/services/tick_gate.hpp"

namespace {

namespace bs = bolter::services;
const std::vector<std::uint64_t> kTicks = {0, 1, 2, 1, 2, 4};

TEST(TickContract, TheGateClassifiesEveryBreakOfTheOrder) {
  bs::TickGate gate;
  const std::array<bs::TickArrival, 6> expected = {
      bs::TickArrival::kFirst, bs::TickArrival::kNext,   bs::TickArrival::kNext,
      bs::TickArrival::kOlder, bs::TickArrival::kRepeat, bs::TickArrival::kNext};
  for (std::size_t i = 0; i < kTicks.size(); ++i) {
    EXPECT_EQ(gate.classify(kTicks[i]), expected[i])
        << "sample " << i << " (tick " << kTicks[i] << ")";
    if (expected[i] == bs::TickArrival::kFirst || expected[i] == bs::TickArrival::kNext) {
      EXPECT_EQ(gate.gap(kTicks[i]), kTicks[i] == 4 ? 1u : 0u);  // only tick 3 is skipped
      gate.answered(kTicks[i]);
    }
  }
  EXPECT_EQ(gate.last(), 4u);
}

class CountingLaw : public bolter::loop::ControlLaw {
 public:
  double update(double r, double y) noexcept override {
    ++calls;
    return r - y;
  }
  int calls = 0;
};

TEST(TickContract, TheControllerRejectsTheReorderedStateAndRepeatsWithoutComputing) {
  namespace jc = bolter::loop;
  CountingLaw law;
  jc::ControllerCore core(law, jc::LoopMode::kRealtime, 3);
  for (std::uint64_t k = 0; k <= 4; ++k) core.on_reference(k, 0.5);  // every reference on time
  std::vector<bool> answered;
  std::vector<bool> repeated;
  for (const auto k : kTicks) {
    const auto c = core.on_state(k, 0.4);
    answered.push_back(c.has_value());
    repeated.push_back(c && c->repeated);
  }
  EXPECT_EQ(answered, (std::vector<bool>{true, true, true, false, true, true}));
  EXPECT_EQ(repeated, (std::vector<bool>{false, false, false, false, true, false}));
  EXPECT_EQ(law.calls, 4);  // ticks 0, 1, 2, 4: the repeat computes nothing
  EXPECT_EQ(core.counters().stale_inputs, 1u);
  EXPECT_EQ(core.counters().repeated, 1u);
  EXPECT_EQ(core.counters().missed_inputs, 1u);  // tick 3
  EXPECT_EQ(core.last()->state_tick, 4u);
}

TEST(TickContract, TheShaperRejectsTheReorderedSetpointAndRepeatsWithoutShaping) {
  bolter::loop::ShaperChannel ch(std::nullopt);  // pass-through: the contract alone
  std::vector<bool> answered;
  for (const auto k : kTicks)
    answered.push_back(ch.on_setpoint(k, 0.1 * static_cast<double>(k)).has_value());
  EXPECT_EQ(answered, (std::vector<bool>{true, true, true, false, true, true}));
  EXPECT_EQ(ch.counters().shaped, 4u);
  EXPECT_EQ(ch.counters().stale, 1u);
  EXPECT_EQ(ch.counters().repeated, 1u);
  EXPECT_EQ(ch.counters().gap_ticks, 1u);
  EXPECT_DOUBLE_EQ(ch.last()->unshaped, 0.4);  // tick 4's setpoint
}

TEST(TickContract, ThePlannerAnswersEachTickOnceAndAReSendRoundOnce) {
  const auto params = bolter::config::load_params(BOLTER_PARAMS_FILE);
  bolter::planner_service::PlannerAdapter adapter(params);
  std::vector<int> answers;  // per tick of six states: how many of them were answered
  for (const auto k : kTicks) {
    int n = 0;
    for (int j = 1; j <= 6; ++j) {
      bolter::msg::JointState s;
      s.joint(static_cast<std::uint8_t>(j));
      s.header().tick(k);
      s.position(0.5);
      n += adapter.on_joint_state(s) ? 1 : 0;
    }
    answers.push_back(n);
  }
  // Tick 0: initialised on its sixth state; 1, 2, 4: the first state of the tick; the reordered
  // 1: none (six stale states); the repeated 2: joint 1 again opens a re-send round, answered once.
  EXPECT_EQ(answers, (std::vector<int>{1, 1, 1, 0, 1, 1}));
  EXPECT_EQ(adapter.counters().stale_states, 6u);
  EXPECT_EQ(adapter.counters().republished, 1u);
}

}  // namespace
