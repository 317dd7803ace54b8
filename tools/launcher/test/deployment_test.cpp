#include "bolter/launcher/deployment.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace bl = bolter::launcher;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

const fs::path kFile = "/tmp/bolter-launcher-test/deploy.yaml";

std::string error_of(const std::string& yaml) {
  try {
    bl::parse_deployment(yaml, kFile);
  } catch (const bl::DeploymentError& e) {
    return e.what();
  }
  return "";
}

constexpr const char* kMinimal = R"(
name: demo
domain: 7
mode: realtime
vendor: fast
processes:
  - name: plant
    service: bolter-plant-emulator
    args: [--mode, "{mode}"]
  - name: controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3]
    vendor: cyclone
    args: [--joint, "{joint}"]
    restart: on-failure
)";

}  // namespace

TEST(Deployment, PerJointEntriesExpandIntoOneProcessEach) {
  const auto d = bl::parse_deployment(kMinimal, kFile);
  EXPECT_EQ(d.name, "demo");
  EXPECT_EQ(d.domain, 7);
  EXPECT_EQ(d.mode, bl::Mode::kRealtime);
  ASSERT_EQ(d.processes.size(), 4u);  // plant + joints 1, 2, 3
  EXPECT_EQ(d.processes[2].name, "controller.2");
  EXPECT_EQ(d.processes[2].joint, 2);
  EXPECT_EQ(d.processes[2].vendor, "cyclone");
  EXPECT_EQ(d.processes[0].vendor, "fast");  // the file's default
  EXPECT_EQ(d.processes[3].restart, bl::RestartPolicy::kOnFailure);
  // No params file: no common args; {joint} is substituted at parse time.
  const std::vector<std::string> expected = {"--joint", "3"};
  EXPECT_EQ(d.processes[3].args, expected);
}

TEST(Deployment, MalformedYamlNamesFileAndLine) {
  const auto e = error_of("name: x\nprocesses: [\n  - {name: a\n");
  EXPECT_THAT(e, HasSubstr(kFile.string()));
  EXPECT_THAT(e, HasSubstr("malformed YAML"));
}

TEST(Deployment, MissingServiceIsNamed) {
  const auto e = error_of("processes:\n  - name: shaper\n    args: []\n");
  EXPECT_THAT(e, HasSubstr("process 'shaper'"));
  EXPECT_THAT(e, HasSubstr("missing 'service'"));
}

TEST(Deployment, UnknownKeysVendorsModesAndPoliciesAreRejected) {
  EXPECT_THAT(error_of("procesess: []\n"), HasSubstr("unknown key 'procesess'"));
  EXPECT_THAT(error_of("processes:\n  - service: a\n    argz: []\n"),
              HasSubstr("unknown key 'argz'"));
  EXPECT_THAT(error_of("vendor: rti\nprocesses:\n  - service: a\n"),
              HasSubstr("unknown vendor 'rti'"));
  EXPECT_THAT(error_of("mode: fast\nprocesses:\n  - service: a\n"),
              HasSubstr("unknown mode 'fast'"));
  EXPECT_THAT(error_of("processes:\n  - service: a\n    restart: sometimes\n"),
              HasSubstr("unknown policy 'sometimes'"));
  EXPECT_THAT(error_of("domain: 300\nprocesses:\n  - service: a\n"), HasSubstr("out of range"));
  EXPECT_THAT(error_of("domain: zero\nprocesses:\n  - service: a\n"),
              HasSubstr("not a finite number"));
}

TEST(Deployment, JointIdsAndNamesAreChecked) {
  EXPECT_THAT(error_of("processes:\n  - name: c.{joint}\n    service: a\n    joints: [0]\n"),
              HasSubstr("joint id 0 is out of range 1..6"));
  EXPECT_THAT(error_of("processes:\n  - name: c\n    service: a\n    joints: [1, 2]\n"),
              HasSubstr("needs '{joint}' in its name"));
  EXPECT_THAT(error_of("processes:\n  - {name: a, service: x}\n  - {name: a, service: y}\n"),
              HasSubstr("duplicate process name 'a'"));
  EXPECT_THAT(error_of("processes: []\n"), HasSubstr("non-empty list"));
  EXPECT_THAT(error_of("name: x\n"), HasSubstr("missing 'processes'"));
}

TEST(Deployment, MissingParamsFileIsNamed) {
  EXPECT_THAT(error_of("params: nowhere.yaml\nprocesses:\n  - service: a\n"),
              HasSubstr("nowhere.yaml' does not exist"));
}

namespace {
// A profile file next to kFile, for transport_profile tests.
void write_profile(const std::string& name, const std::string& text) {
  fs::create_directories(kFile.parent_path());
  std::ofstream(kFile.parent_path() / name) << text;
}
}  // namespace

TEST(Deployment, TransportProfileIsReadAndPassedToEveryProcess) {
  write_profile(
      "lab.yaml",
      "name: lab\nlayout: keyed\nhot_qos: reliable\ncommand_qos: control\nview_rate_hz: 50\n");
  const auto d = bl::parse_deployment(
      "transport_profile: lab.yaml\nprocesses:\n  - name: a\n    service: bolter-shaper\n    "
      "args: [--x]\n",
      kFile);
  EXPECT_EQ(d.transport_profile, kFile.parent_path() / "lab.yaml");
  EXPECT_EQ(d.profile.name, "lab");
  EXPECT_EQ(d.profile.layout, bolter::services::TopicLayout::kKeyed);
  EXPECT_EQ(d.profile.hot_qos, "reliable");
  // The default common args carry it before the process's own.
  const std::vector<std::string> expected = {"--profile", "{profile}", "--x"};
  EXPECT_EQ(d.processes[0].args, expected);
}

TEST(Deployment, BadTransportProfileIsNamedBeforeAnythingStarts) {
  write_profile(
      "bad.yaml",
      "name: bad\nlayout: shared\nhot_qos: control\ncommand_qos: control\nview_rate_hz: 50\n");
  const auto e = error_of("transport_profile: bad.yaml\nprocesses:\n  - service: a\n");
  EXPECT_THAT(e, HasSubstr("transport_profile"));
  EXPECT_THAT(e, HasSubstr("bad.yaml"));
  EXPECT_THAT(e, HasSubstr("unknown topic layout 'shared'"));
  EXPECT_THAT(error_of("transport_profile: none.yaml\nprocesses:\n  - service: a\n"),
              HasSubstr("none.yaml: cannot read the transport profile"));
}

TEST(Deployment, PlaceholdersExpandAndUnknownOnesAreErrors) {
  EXPECT_EQ(bl::expand("{a}-{b}x", {{"a", "1"}, {"b", "two"}}), "1-twox");
  EXPECT_THROW(bl::expand("{nope}", {{"a", "1"}}), bl::DeploymentError);
  EXPECT_THROW(bl::expand("{open", {}), bl::DeploymentError);
}

TEST(Deployment, BinariesAreFoundTwoLevelsDownOrReportedMissing) {
  const fs::path root =
      fs::temp_directory_path() / ("bolter-launcher-bin-" + std::to_string(::getpid()));
  fs::create_directories(root / "services" / "shaper");
  const auto bin = root / "services" / "shaper" / "bolter-shaper";
  std::ofstream(bin) << "#!/bin/sh\n";
  fs::permissions(bin, fs::perms::owner_all);

  auto d = bl::parse_deployment("processes:\n  - service: bolter-shaper\n", kFile);
  bl::resolve_binaries(d, {root});
  EXPECT_EQ(d.processes[0].binary, bin);

  auto missing =
      bl::parse_deployment("processes:\n  - name: sh\n    service: bolter-nope\n", kFile);
  try {
    bl::resolve_binaries(missing, {root});
    ADD_FAILURE() << "a missing binary must throw";
  } catch (const bl::DeploymentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("process 'sh'"));
    EXPECT_THAT(e.what(), HasSubstr("'bolter-nope' not found"));
  }
  fs::remove_all(root);
}

TEST(Deployment, PerArmEntriesExpandIntoOneProcessPerArmWithItsArmAndParams) {
  fs::create_directories(kFile.parent_path());
  std::ofstream(kFile.parent_path() / "both.yaml") << "x: 1\n";
  std::ofstream(kFile.parent_path() / "left.yaml") << "x: 2\n";
  const auto d = bl::parse_deployment(R"(
params: both.yaml
arms:
  - {name: right}
  - {name: left, params: left.yaml}
processes:
  - {name: "{arm}.plant", service: p, arms: all, args: [--record, "plant-{arm}.csv"]}
  - {name: "{arm}.c.{joint}", service: c, arms: [left], joints: [1, 2], args: [--joint, "{joint}"]}
  - {name: recorder, service: r}
)",
                                      kFile);
  ASSERT_EQ(d.arms.size(), 2u);
  EXPECT_EQ(d.arms[0].params, kFile.parent_path() / "both.yaml");  // the top-level's
  EXPECT_EQ(d.arms[1].params, kFile.parent_path() / "left.yaml");
  // right.plant, left.plant, left.c.1, left.c.2, recorder: each per-arm one told its arm.
  ASSERT_EQ(d.processes.size(), 5u);
  EXPECT_EQ(d.processes[0].name, "right.plant");
  EXPECT_EQ(d.processes[0].arm, "right");
  EXPECT_EQ(d.processes[0].params, kFile.parent_path() / "both.yaml");
  const std::vector<std::string> plant_args = {"--params",        "{params}", "--record",
                                               "plant-right.csv", "--arm",    "right"};
  EXPECT_EQ(d.processes[0].args, plant_args);
  EXPECT_EQ(d.processes[1].name, "left.plant");
  EXPECT_EQ(d.processes[1].params, kFile.parent_path() / "left.yaml");
  EXPECT_EQ(d.processes[3].name, "left.c.2");
  const std::vector<std::string> c_args = {"--params", "{params}", "--joint", "2", "--arm", "left"};
  EXPECT_EQ(d.processes[3].args, c_args);
  EXPECT_EQ(d.processes[4].arm, "");  // the machine's: its own topics name the arms
  EXPECT_EQ(d.processes[4].params, kFile.parent_path() / "both.yaml");
}

TEST(Deployment, ArmsAreNamedCheckedAndKnown) {
  const std::string procs = "processes:\n  - {name: \"{arm}.p\", service: p, arms: all}\n";
  EXPECT_THAT(error_of(procs), HasSubstr("arms given but the deployment has no 'arms' section"));
  EXPECT_THAT(error_of("arms: []\n" + procs), HasSubstr("arms: expected a non-empty list"));
  EXPECT_THAT(error_of("arms: [{name: Left}]\n" + procs), HasSubstr("arms[0]: an arm's name"));
  EXPECT_THAT(error_of("arms: [{name: a}, {name: a}]\n" + procs), HasSubstr("duplicate arm 'a'"));
  EXPECT_THAT(error_of("arms: [{name: a, params: nowhere.yaml}]\n" + procs),
              HasSubstr("nowhere.yaml' does not exist"));
  EXPECT_THAT(error_of("arms: [{name: a, side: left}]\n" + procs), HasSubstr("unknown key 'side'"));
  EXPECT_THAT(error_of("arms: [{name: a}]\nprocesses:\n  - {name: p, service: p, arms: all}\n"),
              HasSubstr("needs '{arm}' in its name"));
  EXPECT_THAT(
      error_of("arms: [{name: a}]\nprocesses:\n  - {name: \"{arm}.p\", service: p, arms: [b]}\n"),
      HasSubstr("unknown arm 'b'"));
}
