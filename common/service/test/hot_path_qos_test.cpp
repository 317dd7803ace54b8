// The hot-path QoS names the services take (--hot-qos, --command-qos): each maps to the policy
// its comment in service_runtime.hpp promises, and an unknown name is refused naming the known.
#include <gtest/gtest.h>

#include <bolter/services/transport_profile.hpp>

#include <chrono>
#include <stdexcept>
#include <string>

namespace bs = bolter::services;
namespace bt = bolter::transport;

namespace {
// The catalogue's "control" profile carries a 3 ms deadline (common/transport/src/qos.cpp).
constexpr std::chrono::milliseconds kControlDeadline{3};
}  // namespace

TEST(HotPathQos, ControlIsTheCatalogueProfile) {
  EXPECT_FALSE(bs::hot_path_qos("control").has_value());  // nullopt = the topic's own profile
}

TEST(HotPathQos, NoDeadlineIsBestEffortWithoutADeadline) {
  const auto q = bs::hot_path_qos("no-deadline");
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->reliability, bt::Reliability::kBestEffort);
  EXPECT_FALSE(q->deadline.has_value());
  EXPECT_EQ(q->depth, 1);
}

TEST(HotPathQos, ReliableKeepsTheControlDeadline) {
  const auto q = bs::hot_path_qos("reliable");
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->reliability, bt::Reliability::kReliable);
  ASSERT_TRUE(q->deadline.has_value());
  EXPECT_EQ(*q->deadline, kControlDeadline);
}

TEST(HotPathQos, ReliableNoDeadlineIsTheRawFloorLoopsQos) {
  // tools/bench's --qos reliable: reliable, volatile, keep-last 1, no deadline.
  const auto q = bs::hot_path_qos("reliable-no-deadline");
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->reliability, bt::Reliability::kReliable);
  EXPECT_EQ(q->durability, bt::Durability::kVolatile);
  EXPECT_EQ(q->history, bt::History::kKeepLast);
  EXPECT_EQ(q->depth, 1);
  EXPECT_FALSE(q->deadline.has_value());
}

TEST(HotPathQos, EveryListedNameIsAccepted) {
  for (const auto& name : bs::hot_path_qos_names()) EXPECT_NO_THROW(bs::hot_path_qos(name)) << name;
}

TEST(HotPathQos, UnknownNameIsRefusedNamingTheKnownOnes) {
  try {
    bs::hot_path_qos("fast-please");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fast-please"), std::string::npos) << what;
    EXPECT_NE(what.find("reliable-no-deadline"), std::string::npos) << what;
  }
}
