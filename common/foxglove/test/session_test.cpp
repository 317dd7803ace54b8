// One client's session: each refusal leaves the session as it was, and the rate limit keeps a
// subscription at or below its rate.
#include <gtest/gtest.h>

#include <map>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bolter/foxglove/session.hpp"

namespace fg = bolter::foxglove;
using nlohmann::json;

namespace {

fg::ClientSession session(fg::SessionLimits limits = {}) {
  std::vector<fg::ServerChannel> ch{
      {1, "bolter/joint_state", "bolter::msg::JointState", "idl"},
      {2, "bolter/valve_command", "bolter::msg::ValveCommand", "idl"}};
  return fg::ClientSession(ch, {"bolter/goal", "bolter/emergency_stop"}, limits);
}

// The one Status error a refused frame gets, its message.
std::string refusal(const std::vector<std::string>& replies) {
  if (replies.size() != 1) return "(" + std::to_string(replies.size()) + " replies)";
  const auto j = json::parse(replies[0]);
  EXPECT_EQ(j["op"], "status");
  EXPECT_EQ(j["level"], 2);
  return j["message"];
}

std::vector<std::uint8_t> data_frame(std::uint32_t channel,
                                     const std::vector<std::uint8_t>& payload) {
  // Client Message Data: 0x01, uint32 channel id (little-endian), payload.
  std::vector<std::uint8_t> f;
  f.push_back(0x01);
  for (int i = 0; i < 4; ++i) f.push_back(static_cast<std::uint8_t>(channel >> (8 * i)));
  for (const auto b : payload) f.push_back(b);
  return f;
}

}  // namespace

TEST(FoxgloveSession, GreetsWithServerInfoThenTheAdvertisedChannels) {
  const auto g = session().greeting("bolter-bridge", "42");
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(json::parse(g[0])["op"], "serverInfo");
  EXPECT_EQ(json::parse(g[0])["capabilities"], json::array({"clientPublish"}));
  EXPECT_EQ(json::parse(g[1])["channels"].size(), 2u);
}

TEST(FoxgloveSession, SubscribesAndUnsubscribes) {
  auto s = session();
  EXPECT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":10,"channelId":1}]})").empty());
  EXPECT_EQ(s.subscription_count(), 1u);
  EXPECT_EQ(s.admit(1, 0), 10u);
  EXPECT_FALSE(s.admit(2, 0));  // not subscribed
  EXPECT_TRUE(s.on_text(R"({"op":"unsubscribe","subscriptionIds":[10]})").empty());
  EXPECT_EQ(s.subscription_count(), 0u);
  EXPECT_FALSE(s.admit(1, 1'000'000'000));
}

TEST(FoxgloveSession, RefusedSubscribeChangesNothing) {
  auto s = session();
  ASSERT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})").empty());
  // The second entry names a channel never advertised: the first entry is not taken either.
  EXPECT_EQ(
      refusal(s.on_text(
          R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":2},{"id":3,"channelId":99}]})")),
      "subscribe: channel 99 was never advertised");
  EXPECT_EQ(s.subscription_count(), 1u);
  EXPECT_EQ(refusal(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})")),
            "subscribe: subscription id 1 is in use");
  EXPECT_EQ(refusal(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":1}]})")),
            "subscribe: channel 1 is subscribed already");
  EXPECT_EQ(refusal(s.on_text(R"({"op":"unsubscribe","subscriptionIds":[1,7]})")),
            "unsubscribe: no subscription 7");
  EXPECT_EQ(s.subscription_count(), 1u);
  EXPECT_EQ(refusal(s.on_text("{\"op\":")), "text message is not valid JSON");
  EXPECT_EQ(s.subscription_count(), 1u);
}

TEST(FoxgloveSession, AFloodOfSubscriptionsStopsAtTheLimit) {
  fg::SessionLimits l;
  l.max_subscriptions = 1;
  auto s = session(l);
  ASSERT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})").empty());
  for (int i = 2; i < 100; ++i)
    EXPECT_EQ(refusal(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":)" + std::to_string(i) +
                                R"(,"channelId":2}]})")),
              "subscribe: more than 1 subscriptions");
  EXPECT_EQ(s.subscription_count(), 1u);
}

TEST(FoxgloveSession, RateLimitHoldsAFasterStreamToTheRate) {
  fg::SessionLimits l;
  l.max_rate_hz = 50.0;  // T = 1e9 / 50 = 20 ms, tolerance T/2 = 10 ms
  auto s = session(l);
  ASSERT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})").empty());
  // A 1 kHz stream for one second. The first sample (0 ms) passes and the next is due at 20 ms,
  // admitted from 10 ms on: it passes at 10 ms and the next is due at max(20, 10) + 20 = 40 ms,
  // admitted from 30 ms; from then on one every 20 ms: 0, 10, 30, 50, ... 990 ms, i.e.
  // 2 + (990 - 30) / 20 + 1 = 51 samples: the one-off tolerance, then the rate.
  std::vector<std::uint64_t> passed;
  for (std::uint64_t k = 0; k < 1000; ++k)
    if (s.admit(1, k * 1'000'000)) passed.push_back(k);
  ASSERT_EQ(passed.size(), 51u);
  EXPECT_EQ(passed[1], 10u);
  for (std::size_t i = 2; i < passed.size(); ++i) EXPECT_EQ(passed[i] - passed[i - 1], 20u);
  fg::SessionLimits every;
  every.max_rate_hz = 0;  // no limit
  auto all = session(every);
  ASSERT_TRUE(
      all.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})").empty());
  int n = 0;
  for (std::uint64_t k = 0; k < 1000; ++k)
    if (all.admit(1, k * 1'000'000)) ++n;
  EXPECT_EQ(n, 1000);
}

TEST(FoxgloveSession, AStreamAtTheRateArrivingLatePassesWhole) {
  fg::SessionLimits l;
  l.max_rate_hz = 50.0;  // T = 20 ms
  auto s = session(l);
  ASSERT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})").empty());
  // A 50 Hz view stream taken by polls every 5 ms: sample n written at 20 n ms reaches admit()
  // 0 to 5 ms later (here 0, 4.9, 0, 4.9, ... ms: gaps of 15.1 and 24.9 ms). Each is admitted
  // because it comes at most 4.9 ms before its due time (T/2 = 10 ms of tolerance) and a due
  // time never runs ahead of the written times by more than that: all 100 of two seconds pass.
  // A limit that wanted 20 ms between two samples would drop every second one of the 15.1 ms
  // gaps.
  int sent = 0;
  for (std::uint64_t n = 0; n < 100; ++n)
    if (s.admit(1, n * 20'000'000 + (n % 2) * 4'900'000)) ++sent;
  EXPECT_EQ(sent, 100);
  // The long run stays at the rate: a burst of 1000 samples within 1 ms, 1 s after, passes one.
  int burst = 0;
  for (std::uint64_t k = 0; k < 1000; ++k)
    if (s.admit(1, 3'000'000'000 + k * 1'000)) ++burst;
  EXPECT_EQ(burst, 1);
}

TEST(FoxgloveSession, AClockThatGoesBackDoesNotStopAStream) {
  fg::SessionLimits l;
  l.max_rate_hz = 50.0;
  auto s = session(l);
  ASSERT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})").empty());
  // The stamps are the wall clock's; set back by 10 s the next due time would be 10 s away. A
  // due time more than T + T/2 ahead of now can only come from that, and starts over.
  EXPECT_TRUE(s.admit(1, 10'000'000'000));
  EXPECT_TRUE(s.admit(1, 100'000'000));
  EXPECT_FALSE(s.admit(1, 101'000'000));  // 1 ms later: the rate holds again
  EXPECT_TRUE(s.admit(1, 120'000'000));
}

TEST(FoxgloveSession, AnEverySampleChannelIsNotRateLimited) {
  // Goal statuses ACCEPTED and ACTIVE of one goal 1 ms apart: with the 50 Hz limit the second
  // would be refused (due 20 ms after the first, admitted from 10 ms on); a channel marked
  // every_sample passes all 1000 of a 1 kHz second, while the limited channel beside it in the
  // same session still passes 51 (RateLimitHoldsAFasterStreamToTheRate).
  std::vector<fg::ServerChannel> ch{
      {1, "bolter/goal_status", "bolter::msg::GoalStatus", "idl", true},
      {2, "bolter/joint_state", "bolter::msg::JointState", "idl"}};
  fg::SessionLimits l;
  l.max_rate_hz = 50.0;
  fg::ClientSession s(ch, {}, l);
  ASSERT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1},)"
                        R"({"id":5,"channelId":2}]})")
                  .empty());
  int events = 0, stream = 0;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    if (s.admit(1, k * 1'000'000)) ++events;
    if (s.admit(2, k * 1'000'000)) ++stream;
  }
  EXPECT_EQ(events, 1000);
  EXPECT_EQ(stream, 51);
}

TEST(FoxgloveSession, RateLimitHoldsPerInstanceOfAKeyedTopic) {
  fg::SessionLimits l;
  l.max_rate_hz = 50.0;  // interval 20 ms
  auto s = session(l);
  ASSERT_TRUE(s.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})").empty());
  // Six joints written one after the other every 1 ms for one second: each joint's samples
  // pass as a single stream's would (51 each, RateLimitHoldsAFasterStreamToTheRate), 6 * 51 in
  // all; with one limit for the whole subscription only 51 would pass, all of joint 1.
  std::map<char, int> per_joint;
  for (std::uint64_t k = 0; k < 1000; ++k)
    for (char joint = 1; joint <= 6; ++joint)
      if (s.admit(1, k * 1'000'000, std::string_view(&joint, 1))) ++per_joint[joint];
  ASSERT_EQ(per_joint.size(), 6u);
  for (const auto& [joint, n] : per_joint) EXPECT_EQ(n, 51) << "joint " << int{joint};
  // Keys beyond kMaxInstances share one limit: of 100 keys at one instant the first 64 pass
  // on their own and one more opens the shared limit, which refuses the other 35 (due 20 ms
  // later, admitted from 10 ms on).
  auto t = session(l);
  ASSERT_TRUE(t.on_text(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})").empty());
  int passed = 0;
  for (int key = 0; key < 100; ++key)
    if (t.admit(1, 0, std::to_string(key))) ++passed;
  EXPECT_EQ(passed, static_cast<int>(fg::ClientSession::kMaxInstances) + 1);
}

TEST(FoxgloveSession, ClientsPublishOnlyOnWritableTopicsTheyAdvertised) {
  auto s = session();
  EXPECT_EQ(
      refusal(s.on_text(
          R"({"op":"advertise","channels":[{"id":1,"topic":"bolter/valve_command","encoding":"cdr"}]})")),
      "advertise: clients may not publish to 'bolter/valve_command'");
  EXPECT_EQ(
      refusal(s.on_text(
          R"({"op":"advertise","channels":[{"id":1,"topic":"bolter/goal","encoding":"json"}]})")),
      "advertise: encoding 'json' on 'bolter/goal': this server takes cdr");
  EXPECT_EQ(s.client_channel_count(), 0u);
  const std::vector<std::uint8_t> goal{0, 1, 0, 0, 5};
  EXPECT_EQ(refusal({std::get<std::string>(s.on_binary(data_frame(1, goal)))}),
            "message data on client channel 1, which was never advertised");
  ASSERT_TRUE(
      s.on_text(
           R"({"op":"advertise","channels":[{"id":1,"topic":"bolter/goal","encoding":"cdr"}]})")
          .empty());
  const auto frame = data_frame(1, goal);
  const auto p = s.on_binary(frame);
  ASSERT_TRUE(std::holds_alternative<fg::ClientSession::Publish>(p));
  EXPECT_EQ(std::get<fg::ClientSession::Publish>(p).topic, "bolter/goal");
  EXPECT_EQ(std::get<fg::ClientSession::Publish>(p).payload.size(), goal.size());
  ASSERT_TRUE(s.on_text(R"({"op":"unadvertise","channelIds":[1]})").empty());
  EXPECT_TRUE(std::holds_alternative<std::string>(s.on_binary(frame)));
}

TEST(FoxgloveSession, AServerWithoutWritableTopicsOffersNoPublishing) {
  fg::ClientSession s({}, {});
  EXPECT_EQ(json::parse(s.greeting("b", "1")[0])["capabilities"], json::array());
  EXPECT_EQ(
      refusal(s.on_text(
          R"({"op":"advertise","channels":[{"id":1,"topic":"bolter/goal","encoding":"cdr"}]})")),
      "advertise: clients may not publish to 'bolter/goal'");
}
