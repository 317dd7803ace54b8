// Command authority (bolter/planner/authority.hpp): one station at a time, requests, releases,
// keep-alives, the lapse at exactly the timeout, the implicit grant with a goal.
#include "bolter/planner/authority.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace bolter::planner {
namespace {

using A = AuthorityAction;
using D = AuthorityDecision;

// 0.5 s at Ts = 1 ms: N = 0.5 / 0.001 = 500 ticks.
constexpr std::uint64_t kTimeout = 500;

TEST(AuthorityTimeout, IsTheTimeoutInTicksRoundedAndAtLeastOne) {
  EXPECT_EQ(CommandAuthority::timeout_ticks_of(0.5, 1e-3), 500u);   // 0.5 / 0.001
  EXPECT_EQ(CommandAuthority::timeout_ticks_of(5.0, 2e-3), 2500u);  // 5 / 0.002
  EXPECT_EQ(CommandAuthority::timeout_ticks_of(0.0016, 1e-3), 2u);  // 1.6 rounds to 2
  EXPECT_EQ(CommandAuthority::timeout_ticks_of(0.0004, 1e-3), 1u);  // 0.4 rounds to 0: 1
  EXPECT_THROW(CommandAuthority::timeout_ticks_of(0.0, 1e-3), std::invalid_argument);
  EXPECT_THROW(CommandAuthority::timeout_ticks_of(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(CommandAuthority(0), std::invalid_argument);
}

TEST(Authority, ARequestIsGrantedWhenNobodyHoldsIt) {
  CommandAuthority a(kTimeout);
  EXPECT_FALSE(a.held());
  ASSERT_TRUE(a.request("console-a", A::kRequest, 1, 100));
  EXPECT_EQ(a.holder(), "console-a");
  EXPECT_EQ(a.since_tick(), 100u);
  EXPECT_EQ(a.last().decision, D::kGranted);
  EXPECT_EQ(a.last().station, "console-a");
  EXPECT_EQ(a.last().request_id, 1u);
  EXPECT_EQ(a.last().tick, 100u);
}

TEST(Authority, AnotherStationsRequestIsRefusedNamingTheHolder) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 1, 100);
  ASSERT_TRUE(a.request("console-b", A::kRequest, 1, 150));
  EXPECT_EQ(a.holder(), "console-a");
  EXPECT_EQ(a.last().decision, D::kRefused);
  EXPECT_EQ(a.last().station, "console-b");
  EXPECT_NE(a.last().reason.find("'console-a' holds it"), std::string::npos) << a.last().reason;
}

TEST(Authority, AGoalFromAStationWithoutAuthorityIsRefusedWithTheReason) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 1, 100);
  const GoalAuthority v = a.goal("console-b", 7, 120);
  EXPECT_FALSE(v.allowed);
  EXPECT_FALSE(v.granted);
  // The wording operators see (the task's own example).
  EXPECT_EQ(v.reason, "station 'console-b' has no command authority; 'console-a' holds it");
  EXPECT_TRUE(a.goal("console-a", 8, 121).allowed);
}

TEST(Authority, ReleaseHandsItToTheNextRequest) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 1, 100);
  ASSERT_TRUE(a.request("console-a", A::kRelease, 2, 200));
  EXPECT_FALSE(a.held());
  EXPECT_EQ(a.last().decision, D::kReleased);
  ASSERT_TRUE(a.request("console-b", A::kRequest, 1, 201));
  EXPECT_EQ(a.holder(), "console-b");
  EXPECT_EQ(a.last().decision, D::kGranted);
  EXPECT_FALSE(a.goal("console-a", 9, 202).allowed);
}

TEST(Authority, OnlyTheHolderMayRelease) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 1, 100);
  ASSERT_TRUE(a.request("console-b", A::kRelease, 1, 110));
  EXPECT_EQ(a.last().decision, D::kRefused);
  EXPECT_EQ(a.holder(), "console-a");
}

// Refreshed last at tick L = 300 (its keep-alive), N = 500: still held at L + N - 1 = 799 (499
// silent ticks), lapsed at L + N = 800 (500 silent ticks).
TEST(Authority, TheHoldLapsesAtExactlyTheTimeoutAfterTheLastKeepAlive) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 1, 100);
  EXPECT_FALSE(a.request("console-a", A::kKeepAlive, 2, 300));  // nothing to publish
  EXPECT_EQ(a.refreshed_tick(), 300u);
  for (std::uint64_t t = 301; t <= 799; ++t) ASSERT_FALSE(a.tick(t)) << t;
  EXPECT_EQ(a.holder(), "console-a");
  ASSERT_TRUE(a.tick(800));
  EXPECT_FALSE(a.held());
  EXPECT_EQ(a.last().decision, D::kLapsed);
  EXPECT_EQ(a.last().station, "console-a");
  EXPECT_EQ(a.last().tick, 800u);
  EXPECT_FALSE(a.tick(801));  // reported once
}

// The same boundary seen by another station's request instead of tick(): refused at 799,
// granted at 800 (the lapse and the grant decided together).
TEST(Authority, ARequestAtTheLapseTickIsGrantedOneTickEarlierRefused) {
  CommandAuthority early(kTimeout);
  early.request("console-a", A::kRequest, 1, 300);
  early.request("console-b", A::kRequest, 1, 799);
  EXPECT_EQ(early.last().decision, D::kRefused);
  EXPECT_EQ(early.holder(), "console-a");

  CommandAuthority at(kTimeout);
  at.request("console-a", A::kRequest, 1, 300);
  ASSERT_TRUE(at.request("console-b", A::kRequest, 1, 800));
  EXPECT_EQ(at.last().decision, D::kGranted);
  EXPECT_EQ(at.holder(), "console-b");
  EXPECT_NE(at.last().reason.find("lapsed"), std::string::npos) << at.last().reason;
}

TEST(Authority, KeepAlivesWithinTheTimeoutKeepTheHold) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 1, 0);
  std::uint64_t id = 2;
  for (std::uint64_t t = 1; t <= 10'000; ++t) {
    if (t % 499 == 0) a.request("console-a", A::kKeepAlive, id++, t);  // every 499 < 500 ticks
    ASSERT_FALSE(a.tick(t)) << t;
  }
  EXPECT_EQ(a.holder(), "console-a");
  EXPECT_FALSE(a.goal("console-b", 1, 10'000).allowed);
}

TEST(Authority, TheHoldersGoalsRefreshItsHold) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 1, 0);
  EXPECT_TRUE(a.goal("console-a", 5, 400).allowed);  // refreshed at 400: lapses at 900
  EXPECT_FALSE(a.tick(899));
  EXPECT_TRUE(a.tick(900));
}

TEST(Authority, AKeepAliveFromAStationWithoutAuthorityIsRefused) {
  CommandAuthority a(kTimeout);
  ASSERT_TRUE(a.request("console-b", A::kKeepAlive, 1, 10));
  EXPECT_EQ(a.last().decision, D::kRefused);
  EXPECT_FALSE(a.held());  // a keep-alive never takes authority
  a.request("console-a", A::kRequest, 1, 20);
  ASSERT_TRUE(a.request("console-b", A::kKeepAlive, 2, 30));
  EXPECT_EQ(a.last().decision, D::kRefused);
  EXPECT_EQ(a.holder(), "console-a");
}

// A keep-alive that comes too late (500 ticks after the grant at 0) does not revive the hold:
// refused, and the reason says the hold lapsed.
TEST(Authority, AKeepAliveAfterTheLapseIsRefused) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 1, 0);
  ASSERT_TRUE(a.request("console-a", A::kKeepAlive, 2, 500));
  EXPECT_EQ(a.last().decision, D::kRefused);
  EXPECT_FALSE(a.held());
  EXPECT_NE(a.last().reason.find("lapsed"), std::string::npos) << a.last().reason;
}

TEST(Authority, RepeatedRequestIdsOfAStationAreIgnored) {
  CommandAuthority a(kTimeout);
  a.request("console-a", A::kRequest, 5, 10);
  a.request("console-a", A::kRelease, 6, 20);
  EXPECT_FALSE(a.request("console-a", A::kRequest, 5, 30));  // a re-delivered old request
  EXPECT_FALSE(a.held());
  EXPECT_TRUE(a.request("console-b", A::kRequest, 5, 31));  // the same id from another station
  EXPECT_EQ(a.holder(), "console-b");
}

TEST(Authority, UnnamedStationsAreRefused) {
  CommandAuthority a(kTimeout);
  ASSERT_TRUE(a.request("", A::kRequest, 1, 10));
  EXPECT_EQ(a.last().decision, D::kRefused);
  EXPECT_FALSE(a.held());
  const GoalAuthority v = a.goal("", 1, 11);
  EXPECT_FALSE(v.allowed);
  EXPECT_NE(v.reason.find("needs a source"), std::string::npos) << v.reason;
  EXPECT_FALSE(a.held());
}

TEST(ImplicitGrant, AGoalWhenNobodyHoldsAuthorityGrantsItToItsStation) {
  CommandAuthority a(kTimeout);
  const GoalAuthority v = a.goal("bolter-launch:demo.txt", 1, 0);
  EXPECT_TRUE(v.allowed);
  EXPECT_TRUE(v.granted);
  EXPECT_EQ(a.holder(), "bolter-launch:demo.txt");
  EXPECT_EQ(a.last().decision, D::kGranted);
  EXPECT_EQ(a.last().request_id, 0u);
  // Its next goals: allowed, no new grant.
  const GoalAuthority next = a.goal("bolter-launch:demo.txt", 2, 100);
  EXPECT_TRUE(next.allowed);
  EXPECT_FALSE(next.granted);
  EXPECT_FALSE(a.goal("console-b", 1, 101).allowed);
}

// A scripted station sends no keep-alives: its hold lapses N ticks after its last goal, and its
// next goal takes authority again (nobody holds it then).
TEST(ImplicitGrant, AScriptedStationWithoutKeepAlivesIsGrantedAgainAfterALapse) {
  CommandAuthority a(kTimeout);
  a.goal("bolter-launch:demo.txt", 1, 0);
  const GoalAuthority later = a.goal("bolter-launch:demo.txt", 2, 5'000);
  EXPECT_TRUE(later.allowed);
  EXPECT_TRUE(later.granted);
  EXPECT_EQ(a.holder(), "bolter-launch:demo.txt");
  EXPECT_EQ(a.since_tick(), 5'000u);
}

TEST(ImplicitGrant, AnotherStationsGoalAfterTheLapseTakesAuthority) {
  CommandAuthority a(kTimeout);
  a.goal("console-a", 1, 0);
  EXPECT_FALSE(a.goal("console-b", 1, 499).allowed);  // 0 + 500 - 1: still a's
  const GoalAuthority v = a.goal("console-b", 2, 500);
  EXPECT_TRUE(v.allowed);
  EXPECT_TRUE(v.granted);
  EXPECT_EQ(a.holder(), "console-b");
}

TEST(Authority, NamesDecisionsAndActions) {
  EXPECT_EQ(to_string(D::kLapsed), "lapsed");
  EXPECT_EQ(to_string(A::kKeepAlive), "keepalive");
}

}  // namespace
}  // namespace bolter::planner
