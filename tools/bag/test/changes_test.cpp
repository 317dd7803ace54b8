// The parameter changes in effect in a recording (effective_changes) and their comparison with
// a replay's (compare_changes), on synthetic recordings written row by row.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace fs = std::filesystem;
namespace br = bolter::recorder;
namespace bb = bolter::bag;
namespace msg = bolter::msg;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

namespace {

struct Recording {
  bool with_gain_request = true;
};

// Joint 3's controller: request 1 (kp 0.2) re-sent twice, answered PENDING, then ACCEPTED at
// tick 40 (repeated by a later status); joint 4's: request 5 refused. The shaper: request 1 of
// joint 2 (the same id from another sender's numbering) ACCEPTED at tick 60.
fs::path write(const std::string& name, const Recording& r) {
  const auto file =
      fs::temp_directory_path() / fmt::format("bolter-changes-{}-{}.bag", name, ::getpid());
  br::BagWriter w(file, true);
  w.set_metadata("mode", "lockstep");
  const auto tp = w.add_topic("bolter/parameter_change", "bolter::msg::ParameterChange", "", "q");
  const auto tc = w.add_topic("bolter/controller_status", "bolter::msg::ControllerStatus", "", "q");
  const auto tsh = w.add_topic("bolter/shaper_status", "bolter::msg::ShaperStatus", "", "q");
  w.begin();
  const auto console = w.add_writer(tp, "aa");
  const auto ctl = w.add_writer(tc, "bb");
  const auto shaper = w.add_writer(tsh, "cc");
  std::vector<std::vector<std::byte>> keep;
  std::uint64_t seq = 0;
  const auto add = [&](std::int64_t topic, std::int64_t writer, std::vector<std::byte> bytes) {
    keep.push_back(std::move(bytes));
    ++seq;
    w.add_sample({topic, writer, static_cast<std::int64_t>(seq), static_cast<std::int64_t>(seq),
                  seq, 0, keep.back()});
  };
  msg::ParameterChange gain;
  gain.request_id(1);
  gain.joint(3);
  gain.kind(msg::CHANGE_SET_GAINS);
  gain.at_tick(35);
  gain.kp(0.2);
  if (r.with_gain_request)
    for (int i = 0; i < 2; ++i) add(tp, console, br::encode(gain));
  msg::ParameterChange refused = gain;
  refused.request_id(5);
  refused.joint(4);
  add(tp, console, br::encode(refused));
  msg::ParameterChange sh;
  sh.request_id(1);
  sh.joint(2);
  sh.kind(msg::CHANGE_SHAPER);
  sh.shaper_type("zv");
  sh.shaper_auto(true);
  add(tp, console, br::encode(sh));
  const auto status = [&](int joint, std::uint64_t id, msg::ChangeResult res, std::uint64_t tick) {
    msg::ControllerStatus s;
    s.joint(static_cast<std::uint8_t>(joint));
    s.change_id(id);
    s.change_result(res);
    s.change_tick(tick);
    add(tc, ctl, br::encode(s));
  };
  status(3, 1, msg::CHANGE_PENDING, 35);
  status(4, 5, msg::CHANGE_REFUSED, 0);
  status(3, 1, msg::CHANGE_ACCEPTED, 40);
  status(3, 1, msg::CHANGE_ACCEPTED, 40);  // a later status repeats the newest answer
  msg::ShaperStatus s;
  s.joint(2);
  s.change_id(1);
  s.change_result(msg::CHANGE_ACCEPTED);
  s.change_tick(60);
  add(tsh, shaper, br::encode(s));
  w.commit();
  w.finish();
  return file;
}

bb::EffectiveChange change(bb::ChangeTarget t, int joint, std::uint64_t id, std::uint64_t tick) {
  bb::EffectiveChange c;
  c.target = t;
  c.joint = joint;
  c.tick = tick;
  c.request.request_id(id);
  return c;
}

}  // namespace

TEST(EffectiveChanges, TakesEachAcceptedRequestAtTheTickItsServiceAnswered) {
  const auto file = write("ok", {});
  const auto changes = bb::effective_changes(br::BagReader(file));
  ASSERT_EQ(changes.size(), 2u);  // the refused one never took effect
  EXPECT_EQ(changes[0].target, bb::ChangeTarget::kController);
  EXPECT_EQ(changes[0].joint, 3);
  EXPECT_EQ(changes[0].tick, 40u);
  EXPECT_EQ(changes[0].request.kp(), 0.2);
  // Replayed for the tick it took effect at, not the one it asked for (35).
  EXPECT_EQ(changes[0].request.at_tick(), 40u);
  EXPECT_EQ(changes[1].target, bb::ChangeTarget::kShaper);
  EXPECT_EQ(changes[1].joint, 2);
  EXPECT_EQ(changes[1].tick, 60u);
  EXPECT_EQ(changes[1].request.shaper_type().to_string(), "zv");
  EXPECT_EQ(bb::describe(changes[1]), "parameter change 1 of joint 2's shaper");
  // check-component's view: joint 3's controller only.
  const auto j3 = bb::recorded_changes(br::BagReader(file), 3);
  ASSERT_EQ(j3.size(), 1u);
  EXPECT_EQ(j3.begin()->first, 40u);
  fs::remove(file);
}

TEST(EffectiveChanges, RefusesAnAnswerWhoseRequestTheRecordingLacks) {
  const auto file = write("incomplete", {.with_gain_request = false});
  try {
    (void)bb::effective_changes(br::BagReader(file));
    ADD_FAILURE() << "accepted an incomplete recording";
  } catch (const br::BagError& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint 3's controller took parameter change 1 into effect at "
                                    "tick 40, but bolter/parameter_change holds no such request"));
  }
  // A replay's recording holds the answers only: read without the requests.
  const auto answers = bb::effective_changes(br::BagReader(file), false);
  ASSERT_EQ(answers.size(), 2u);
  EXPECT_EQ(answers[0].request.request_id(), 1u);
  fs::remove(file);
}

TEST(CompareChanges, NamesEveryChangeAtAnotherTickMissingOrExtra) {
  using T = bb::ChangeTarget;
  const std::vector<bb::EffectiveChange> recorded = {change(T::kController, 3, 1, 40),
                                                     change(T::kShaper, 2, 1, 60),
                                                     change(T::kController, 3, 2, 90)};
  EXPECT_TRUE(bb::compare_changes(recorded, recorded).empty());
  const std::vector<bb::EffectiveChange> replayed = {change(T::kController, 3, 1, 40),
                                                     change(T::kShaper, 2, 1, 61),
                                                     change(T::kController, 5, 7, 10)};
  EXPECT_THAT(
      bb::compare_changes(recorded, replayed),
      ElementsAre("parameter change 1 of joint 2's shaper: in effect from tick 60 in the "
                  "recording, from tick 61 in the replay",
                  "parameter change 2 of joint 3's controller: in effect from tick 90 in the "
                  "recording, never in the replay",
                  "parameter change 7 of joint 5's controller: in effect from tick 10 in the "
                  "replay only"));
}

// A feed-forward switch is the controller's (answered in ControllerStatus), a load change the
// plant emulator's (PlantStatus): joint 1's load request 9 (the same joint and id as the
// controller's feed-forward request 9, from another numbering) accepted at tick 70, the
// feed-forward at tick 50. Each is matched with its own request and target.
TEST(EffectiveChanges, FeedForwardIsTheControllersAndLoadThePlantEmulators) {
  const auto file =
      fs::temp_directory_path() / fmt::format("bolter-changes-ffload-{}.bag", ::getpid());
  {
    br::BagWriter w(file, true);
    w.set_metadata("mode", "lockstep");
    const auto tp = w.add_topic("bolter/parameter_change", "bolter::msg::ParameterChange", "", "q");
    const auto tc =
        w.add_topic("bolter/controller_status", "bolter::msg::ControllerStatus", "", "q");
    const auto tpl = w.add_topic("bolter/plant_status", "bolter::msg::PlantStatus", "", "q");
    w.begin();
    const auto console = w.add_writer(tp, "aa");
    const auto ctl = w.add_writer(tc, "bb");
    const auto plant = w.add_writer(tpl, "cc");
    std::vector<std::vector<std::byte>> keep;
    std::int64_t seq = 0;
    const auto add = [&](std::int64_t topic, std::int64_t writer, std::vector<std::byte> bytes) {
      keep.push_back(std::move(bytes));
      ++seq;
      w.add_sample({topic, writer, seq, seq, static_cast<std::uint64_t>(seq), 0, keep.back()});
    };
    msg::ParameterChange ff;
    ff.request_id(9);
    ff.joint(1);
    ff.kind(msg::CHANGE_FEEDFORWARD);
    ff.feedforward("velocity");
    add(tp, console, br::encode(ff));
    msg::ParameterChange load;
    load.request_id(9);
    load.joint(1);
    load.kind(msg::CHANGE_LOAD);
    load.force_n(-5000.0);
    add(tp, console, br::encode(load));
    msg::ControllerStatus cs;
    cs.joint(1);
    cs.change_id(9);
    cs.change_result(msg::CHANGE_ACCEPTED);
    cs.change_tick(50);
    add(tc, ctl, br::encode(cs));
    msg::PlantStatus ps;
    ps.joint(1);
    ps.change_id(9);
    ps.change_result(msg::CHANGE_ACCEPTED);
    ps.change_tick(70);
    ps.force_n(-5000.0);
    add(tpl, plant, br::encode(ps));
    w.commit();
    w.finish();
  }
  const auto changes = bb::effective_changes(br::BagReader(file));
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].target, bb::ChangeTarget::kController);
  EXPECT_EQ(changes[0].tick, 50u);
  EXPECT_EQ(changes[0].request.kind(), msg::CHANGE_FEEDFORWARD);
  EXPECT_EQ(changes[0].request.feedforward().to_string(), "velocity");
  EXPECT_EQ(changes[1].target, bb::ChangeTarget::kPlant);
  EXPECT_EQ(changes[1].tick, 70u);
  EXPECT_EQ(changes[1].request.kind(), msg::CHANGE_LOAD);
  EXPECT_EQ(changes[1].request.force_n(), -5000.0);
  EXPECT_EQ(changes[1].request.at_tick(), 70u);
  EXPECT_EQ(bb::describe(changes[1]), "parameter change 9 of joint 1's plant");
  fs::remove(file);
}
