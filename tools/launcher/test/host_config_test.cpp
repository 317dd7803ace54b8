#include "bolter/launcher/host_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bolter/launcher/deployment.hpp"

namespace bl = bolter::launcher;
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

const fs::path kFile = "/tmp/bolter-launcher-test/multi.yaml";

constexpr const char* kMulti = R"(
name: onboard
domain: 9
mode: realtime
vendor: cyclone
hosts:
  - {name: A, address: 10.1.0.1, interface: vethA, vendor: fast, console: true}
  - {name: B, address: 10.1.0.2, interface: vethB}
  - {name: C, address: 10.1.0.3, interface: vethC}
processes:
  - name: planner
    service: bolter-planner
    host: A
    restart: on-failure
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3, 4, 5, 6]
    host: B
    args: [--joint, "{joint}", --mode, "{mode}"]
    restart: always
  - name: plant_emulator
    service: bolter-plant-emulator
    host: C
    vendor: fast
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant.csv"]
)";

std::string error_of(const std::string& yaml) {
  try {
    bl::parse_deployment(yaml, kFile);
  } catch (const bl::DeploymentError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

}  // namespace

TEST(MultiHostDeployment, VendorComesFromTheProcessThenItsHostThenTheFile) {
  const auto d = bl::parse_deployment(kMulti, kFile);
  ASSERT_EQ(d.hosts.size(), 3u);
  EXPECT_EQ(d.processes[0].vendor, "fast");      // host A's
  EXPECT_EQ(d.processes[1].vendor, "cyclone");   // host B inherits the file's
  EXPECT_EQ(d.processes.back().vendor, "fast");  // its own, on host C
  EXPECT_EQ(d.processes[3].host, "B");
}

TEST(MultiHostDeployment, AHostsShareHoldsOnlyItsProcesses) {
  const auto d = bl::for_host(bl::parse_deployment(kMulti, kFile), "B");
  ASSERT_EQ(d.processes.size(), 6u);
  for (const auto& p : d.processes) EXPECT_EQ(p.host, "B");
}

TEST(MultiHostDeployment, AnUnknownHostIsAnErrorNamingTheKnownOnes) {
  const auto d = bl::parse_deployment(kMulti, kFile);
  try {
    bl::for_host(d, "D");
    FAIL() << "no error";
  } catch (const bl::DeploymentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown host 'D' (hosts: A, B, C)"));
  }
}

TEST(MultiHostDeployment, BadHostEntriesAreErrorsNamingTheProblem) {
  EXPECT_THAT(error_of(replaced(kMulti, "10.1.0.2", "10.1.0")),
              HasSubstr("host 'B': address '10.1.0' is not an IPv4 address"));
  EXPECT_THAT(error_of(replaced(kMulti, "10.1.0.2", "10.1.0.1")),
              HasSubstr("address 10.1.0.1 is already another host's"));
  EXPECT_THAT(error_of(replaced(kMulti, "host: C", "host: Z")),
              HasSubstr("process 'plant_emulator': unknown host 'Z'"));
  EXPECT_THAT(error_of(replaced(kMulti, "    host: A\n", "")),
              HasSubstr("process 'planner': missing 'host'"));
  EXPECT_THAT(error_of(replaced(kMulti, ", console: true", "")),
              HasSubstr("exactly one host needs 'console: true'"));
  EXPECT_THAT(error_of(replaced(kMulti, "interface: vethC}", "interface: vethC, port: 1}")),
              HasSubstr("host 'C': unknown key 'port'"));
  EXPECT_THAT(error_of(replaced(kMulti, "{name: C, address: 10.1.0.3, interface: vethC}",
                                "{name: C, address: 10.1.0.3}")),
              HasSubstr("host 'C': missing 'interface'"));
}

TEST(MultiHostDeployment, AHostOutsideAMultiHostFileIsAnError) {
  const std::string single = R"(
processes:
  - name: plant
    service: bolter-plant-emulator
    host: C
)";
  EXPECT_THAT(error_of(single), HasSubstr("host 'C' given but the deployment has no 'hosts'"));
}

TEST(HostDds, CycloneIsUnicastToEveryHostOnTheHostsInterface) {
  const auto d = bl::parse_deployment(kMulti, kFile);
  const auto xml = bl::cyclone_network_xml(bl::host_network(d, d.hosts[1]));
  EXPECT_THAT(xml, HasSubstr("<NetworkInterface name=\"vethB\"/>"));
  EXPECT_THAT(xml, HasSubstr("<AllowMulticast>false</AllowMulticast>"));
  for (const char* a : {"10.1.0.1", "10.1.0.2", "10.1.0.3"})
    EXPECT_THAT(xml, HasSubstr(std::string("<Peer address=\"") + a + "\"/>"));
  EXPECT_THAT(xml, HasSubstr("<MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>"));
}

TEST(HostDds, FastIsUdpOnlyOnTheHostsAddressWithEveryHostAsInitialPeer) {
  const auto d = bl::parse_deployment(kMulti, kFile);
  const auto xml = bl::fast_xml(bl::host_network(d, d.hosts[0]), std::nullopt);
  EXPECT_THAT(xml, HasSubstr("<useBuiltinTransports>false</useBuiltinTransports>"));
  EXPECT_THAT(xml, HasSubstr("<interfaceWhiteList>\n          <address>10.1.0.1</address>"));
  EXPECT_THAT(xml, HasSubstr("is_default_profile=\"true\""));
  EXPECT_THAT(xml, HasSubstr("<maxInitialPeersRange>32</maxInitialPeersRange>"));
  const auto peers = xml.substr(xml.find("<initialPeersList>"),
                                xml.find("</initialPeersList>") - xml.find("<initialPeersList>"));
  for (const char* a : {"10.1.0.1", "10.1.0.2", "10.1.0.3"})
    EXPECT_THAT(peers, HasSubstr(std::string("<address>") + a + "</address>"));
  EXPECT_THAT(xml, Not(HasSubstr("dds.sec.")));
}

TEST(HostDds, SecurityNamesEachParticipantsOwnIdentity) {
  const fs::path pki = "/tmp/bolter-launcher-test/pki";
  fs::create_directories(pki / "identities");
  for (const char* f :
       {"ca_cert.pem", "governance-encrypt.p7s", "permissions.p7s", "identities/planner_cert.pem",
        "identities/planner_key.pem", "identities/console_cert.pem", "identities/console_key.pem"})
    std::ofstream(pki / f) << "x";
  auto d = bl::parse_deployment(kMulti, kFile);
  d.security = bl::Deployment::Security{pki, "encrypt"};
  const auto cfg = bl::host_dds(d, &d.hosts[0], "/run/x", std::nullopt, true);
  const auto& fast = cfg.files.at("/run/x/fast-planner.xml");
  EXPECT_THAT(fast, HasSubstr("file:///tmp/bolter-launcher-test/pki/identities/planner_cert.pem"));
  EXPECT_THAT(fast, HasSubstr("<name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC"));
  EXPECT_THAT(cfg.files.at("/run/x/cyclone-security-console.xml"),
              HasSubstr("<PrivateKey>file:/tmp/bolter-launcher-test/pki/identities/console_key"));
  // The Cyclone URI chains the network file and the identity's security fragment.
  const auto& env = cfg.env.at("planner");
  EXPECT_EQ(env[0].second, "file:///run/x/cyclone.xml,file:///run/x/cyclone-security-planner.xml");
  // Host B's controllers have no identity files here: an error naming the missing file.
  try {
    bl::host_dds(d, &d.hosts[1], "/run/x", std::nullopt, true);
    FAIL() << "no error";
  } catch (const bl::DeploymentError& e) {
    EXPECT_THAT(e.what(), HasSubstr("identities/joint_controller.1_cert.pem is missing"));
  }
}

TEST(SystemdUnits, ControllersShareOneTemplateAndTheTargetWantsEveryInstance) {
  const auto d = bl::parse_deployment(kMulti, kFile);
  const auto units = bl::systemd_units(d, d.hosts[1], "/opt/bolter");
  ASSERT_EQ(units.size(), 2u);
  const auto& tpl = units.at("bolter-joint-controller@.service");
  EXPECT_THAT(tpl, HasSubstr("ExecStart=/opt/bolter/bin/bolter-joint-controller --joint %i "
                             "--mode realtime\n"));
  EXPECT_THAT(tpl, HasSubstr("EnvironmentFile=/opt/bolter/etc/dds/B/joint_controller.%i.env"));
  EXPECT_THAT(tpl, HasSubstr("Restart=always"));
  const auto& target = units.at("bolter-B.target");
  for (int j = 1; j <= 6; ++j)
    EXPECT_THAT(target,
                HasSubstr("Wants=bolter-joint-controller@" + std::to_string(j) + ".service"));
}

TEST(SystemdUnits, RunTimePlaceholdersTakeTheirUnattendedValues) {
  const auto d = bl::parse_deployment(kMulti, kFile);
  const auto units = bl::systemd_units(d, d.hosts[2], "/opt/bolter");
  const auto& plant = units.at("bolter-plant-emulator.service");
  // No scenario under systemd: no end, no breakpoints; recordings in the state directory.
  EXPECT_THAT(plant, HasSubstr("--ticks 0 --breakpoints \"\" --record /var/lib/bolter/plant.csv"));
  EXPECT_THAT(plant, HasSubstr("Restart=no"));
  EXPECT_THAT(plant, HasSubstr("PartOf=bolter-C.target"));
}
