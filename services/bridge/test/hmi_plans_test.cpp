// The bolting plans the bridge offers its HMI (hmi_plans.hpp): the shipped plans directory on
// one boom and on two, and files that cannot be used, each listed with the reason.
#include "hmi_plans.hpp"

#include "bolter/testing/temp_dir.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bolter/msgs.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace fs = std::filesystem;
using bolter::bridge::hmi_plans;
using bolter::testing::TempDir;
using testing::HasSubstr;

namespace {

const fs::path kDeploy = fs::path(BOLTER_SOURCE_DIR_PATH) / "deploy";
const std::string kGeometry = (kDeploy / "params/boom-geometry.yaml").string();
const std::string kParams = (kDeploy / "params/joints.yaml").string();

const nlohmann::json& plan(const nlohmann::json& plans, const std::string& file) {
  for (const auto& p : plans)
    if (p["file"] == file) return p;
  throw std::runtime_error(file + " not listed");
}

}  // namespace

TEST(HmiPlans, OneBoomIsOfferedItsPlanWithTheRunnersGoalsForEachHole) {
  const auto plans = hmi_plans((kDeploy / "plans").string(), kGeometry, kParams, {});
  const auto& right = plan(plans, "roof-3x3.yaml");
  ASSERT_FALSE(right.contains("error")) << right["error"];
  EXPECT_EQ(right["boom"], "right");
  EXPECT_EQ(right["arm"], "");           // a one-boom machine's plain topics
  ASSERT_EQ(right["holes"].size(), 9u);  // 3 rows x 3 holes
  // Hole 1, row 1's rib-side hole (roof-3x3.yaml): collar (1.95, -2.0, 3.5) m on the roof, leaning
  // 15 deg over the right rib, so the feed axis is d = (0, -sin 15, cos 15); the standoff point
  // is 0.5 m short of the collar along it, c - 0.5 d.
  const auto& h = right["holes"][0];
  EXPECT_EQ(h["number"], 1);
  EXPECT_EQ(h["label"], "row 1 hole 1");
  const double s = std::sin(15 * std::numbers::pi / 180), c = std::cos(15 * std::numbers::pi / 180);
  const double want[6] = {1.95, -2.0 + 0.5 * s, 3.5 - 0.5 * c, 0.0, -s, c};
  EXPECT_EQ(h["position"]["kind"], static_cast<int>(bolter::msg::GOAL_TOOL_POSE));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(h["position"]["target"][i].get<double>(), want[i], 1e-12);
  // Then, after the confirmation, the feed in by standoff + depth (0.5 + 0.4 m) and out again.
  ASSERT_EQ(h["drill"].size(), 2u);
  EXPECT_EQ(h["drill"][0]["kind"], static_cast<int>(bolter::msg::GOAL_FEED));
  EXPECT_NEAR(h["drill"][0]["target"][0].get<double>(), 0.9, 1e-12);
  EXPECT_EQ(h["drill"][1]["kind"], static_cast<int>(bolter::msg::GOAL_FEED));
  EXPECT_NEAR(h["drill"][1]["target"][0].get<double>(), -0.9, 1e-12);
  EXPECT_EQ(h["drill"][0]["text"], "approach 0.9");
  // The left boom's plan is not this machine's.
  EXPECT_THAT(plan(plans, "roof-3x3-left.yaml")["error"].get<std::string>(),
              HasSubstr("for the left boom (its 'boom' key); this bridge's machine has one boom, "
                        "right"));
}

TEST(HmiPlans, TwoBoomsAreOfferedEachTheirOwnPlan) {
  const auto plans = hmi_plans((kDeploy / "plans").string(), kGeometry, kParams, {"right", "left"});
  const auto& left = plan(plans, "roof-3x3-left.yaml");
  ASSERT_FALSE(left.contains("error")) << left["error"];
  EXPECT_EQ(left["arm"], "left");
  EXPECT_EQ(plan(plans, "roof-3x3.yaml")["arm"], "right");
  // roof-3x3-left.yaml is roof-3x3.yaml reflected in the centreline: its first standoff is y > 0.
  EXPECT_GT(left["holes"][0]["position"]["target"][1].get<double>(), 0.0);
  EXPECT_THAT(plan(hmi_plans((kDeploy / "plans").string(), kGeometry, kParams, {"front"}),
                   "roof-3x3.yaml")["error"]
                  .get<std::string>(),
              HasSubstr("for the right boom (its 'boom' key); this bridge serves front"));
}

TEST(HmiPlans, FilesThatCannotBeUsedAreListedWithTheReason) {
  const TempDir d("bolter-plans-test");
  d.write("a-garbage.yaml", "version: 1\nboom: [right\n");
  std::ostringstream read;
  read << std::ifstream(kDeploy / "plans/roof-3x3.yaml").rdbuf();
  const std::string text = read.str();
  const std::string first = "first_along_m: 1.95";
  ASSERT_NE(text.find(first), std::string::npos);
  d.write("b-far.yaml",
          std::string(text).replace(text.find(first), first.size(), "first_along_m: 4.50"));
  d.write("c-notes.txt", "not a plan");
  const auto plans = hmi_plans(d.path.string(), kGeometry, kParams, {});
  ASSERT_EQ(plans.size(), 2u);  // the .txt is not a plan
  EXPECT_THAT(plan(plans, "a-garbage.yaml")["error"].get<std::string>(),
              HasSubstr("a-garbage.yaml"));
  EXPECT_THAT(plan(plans, "b-far.yaml")["error"].get<std::string>(),
              HasSubstr("is outside the workspace"));
  // Without the geometry nothing can be checked: nothing is offered.
  EXPECT_THAT(
      hmi_plans((kDeploy / "plans").string(), "", kParams, {})[0]["error"].get<std::string>(),
      HasSubstr("needs the boom's geometry"));
  EXPECT_TRUE(hmi_plans((d.path / "none").string(), kGeometry, kParams, {}).empty());
  EXPECT_THROW(hmi_plans((d.path / "c-notes.txt").string(), kGeometry, kParams, {}),
               std::invalid_argument);
}
