// The deployment-wide transport profile between real service processes over real DDS: a shaper
// and a joint controller that start with disagreeing profiles each log an error naming the
// other process, the topic and the setting; with the same profile each logs the agreement and no
// error. Each pair runs on two vendors (Fast DDS and Cyclone, both ways); each ctest entry runs
// in its own network namespace. Neither process reaches READY here (no planner, no plant): the
// announcement is made as the participant starts, before the READY wait.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "process_support.hpp"

namespace {

namespace fs = std::filesystem;
using bolter::recorder::testing::Child;
using bolter::recorder::testing::fresh_dir;
using namespace std::chrono_literals;

const std::string kSource = BOLTER_SOURCE_DIR_PATH;
const std::string kParams = kSource + "/deploy/params/joints.yaml";
const std::string kDefaultProfile = kSource + "/deploy/profiles/default.yaml";
const std::string kControlProfile = kSource + "/deploy/profiles/control.yaml";
// Cross-vendor discovery takes about a second (common/transport/README.md); generous for
// sanitizer and loaded machines.
constexpr auto kTimeout = 20s;

std::string host() {
  char h[256] = {};
  ::gethostname(h, sizeof h - 1);
  return h;
}

struct Pair {
  fs::path dir;
  Child shaper;
  Child controller;
  Pair(const std::string& name, const std::string& shaper_vendor,
       const std::vector<std::string>& shaper_args, const std::string& controller_vendor,
       const std::vector<std::string>& controller_args)
      : dir(fresh_dir(name)),
        shaper(with({BOLTER_SHAPER_BINARY, "--params", kParams, "--joints", "1", "--dds-vendor",
                     shaper_vendor},
                    shaper_args),
               dir / "shaper.log"),
        controller(with({BOLTER_CONTROLLER_BINARY, "--joint", "1", "--params", kParams,
                         "--dds-vendor", controller_vendor},
                        controller_args),
                   dir / "controller.log") {}
  ~Pair() {
    shaper.signal(SIGTERM);
    controller.signal(SIGTERM);
    shaper.wait();
    controller.wait();
    fs::remove_all(dir);
  }
  static std::vector<std::string> with(std::vector<std::string> a,
                                       const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
  std::string logs() const {
    return "--- shaper:\n" + shaper.output() + "--- controller:\n" + controller.output();
  }
};

// How each process names the other in its messages (transport_profile.hpp, describe()).
std::string who(const std::string& process, const Child& c, const std::string& profile) {
  return process + " on host " + host() + " (pid " + std::to_string(c.pid()) + ", profile '" +
         profile + "')";
}

// The controller reliable on the hot path, the shaper best-effort: the per-joint reference the
// shaper writes and the controller reads disagrees in reliability. Expected wording: "no-deadline"
// is best-effort, "reliable-no-deadline" reliable (service_runtime.hpp), and the process that
// logs says "this process" for its own side.
void expect_reliability_mismatch(const std::string& shaper_vendor,
                                 const std::string& controller_vendor) {
  Pair p("profile-reliability-" + shaper_vendor, shaper_vendor, {"--profile", kDefaultProfile},
         controller_vendor, {"--hot-qos", "reliable-no-deadline"});
  const std::string at_controller = who("shaper", p.shaper, "default") +
                                    ": topic bolter/reference/1 reliability best_effort, this "
                                    "process reliable";
  const std::string at_shaper = who("joint_controller.1", p.controller, "default") +
                                ": topic bolter/reference/1 reliability reliable, this process "
                                "best_effort";
  EXPECT_TRUE(p.controller.wait_for_output(at_controller, kTimeout)) << p.logs();
  EXPECT_TRUE(p.shaper.wait_for_output(at_shaper, kTimeout)) << p.logs();
  // The state topic differs the same way; the catalogue topics do not differ.
  EXPECT_NE(p.controller.output().find("topic bolter/joint_state/6 reliability best_effort"),
            std::string::npos)
      << p.logs();
  EXPECT_EQ(p.controller.output().find("topic bolter/goal "), std::string::npos) << p.logs();
  EXPECT_NE(p.controller.output().find(": error: "), std::string::npos) << p.logs();
}

TEST(TransportProfile, DisagreeingHotQosIsNamedShaperCycloneControllerFast) {
  expect_reliability_mismatch("cyclone", "fast");
}

TEST(TransportProfile, DisagreeingHotQosIsNamedShaperFastControllerCyclone) {
  expect_reliability_mismatch("fast", "cyclone");
}

TEST(TransportProfile, DisagreeingLayoutNamesTheMissingTopics) {
  // The shaper on the keyed layout writes no bolter/reference/1, which the controller reads.
  Pair p("profile-layout", "fast", {"--topics", "keyed"}, "cyclone", {});
  EXPECT_TRUE(p.controller.wait_for_output(
      who("shaper", p.shaper, "default") +
          ": topic bolter/reference/1 absent in its layout, present in this process's",
      kTimeout))
      << p.logs();
  EXPECT_TRUE(p.shaper.wait_for_output(
      who("joint_controller.1", p.controller, "default") +
          ": topic bolter/reference/1 present in its layout, absent in this process's",
      kTimeout))
      << p.logs();
}

TEST(TransportProfile, AgreeingProfilesLogTheAgreementAndNoError) {
  // One from the file, one from the equivalent flags: the same settings, so they agree.
  Pair p("profile-agree", "cyclone", {"--profile", kControlProfile}, "fast",
         {"--hot-qos", "control", "--command-qos", "control"});
  EXPECT_TRUE(p.controller.wait_for_output("agrees with shaper on host " + host(), kTimeout))
      << p.logs();
  EXPECT_TRUE(
      p.shaper.wait_for_output("agrees with joint_controller.1 on host " + host(), kTimeout))
      << p.logs();
  for (const auto& log : {p.shaper.output(), p.controller.output()}) {
    EXPECT_EQ(log.find("disagrees"), std::string::npos) << p.logs();
    EXPECT_EQ(log.find("mismatch"), std::string::npos) << p.logs();
    EXPECT_EQ(log.find(": error: "), std::string::npos) << p.logs();
    EXPECT_EQ(log.find(": warning: "), std::string::npos) << p.logs();
  }
}

TEST(TransportProfile, AFlagThatContradictsTheProfileIsAUsageErrorNamingBoth) {
  const auto dir = fresh_dir("profile-usage");
  Child c({BOLTER_CONTROLLER_BINARY, "--joint", "1", "--params", kParams, "--profile",
           kControlProfile, "--hot-qos", "reliable"},
          dir / "controller.log");
  EXPECT_EQ(c.wait(), 2) << c.output();
  EXPECT_NE(c.output().find("--hot-qos reliable conflicts with --profile " + kControlProfile +
                            " (hot_qos: control)"),
            std::string::npos)
      << c.output();
  fs::remove_all(dir);
}

}  // namespace
