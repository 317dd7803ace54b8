// The files a recording stores for a replay: its deployment and its parameter file, as
// `bolter-bag check` takes them (tools/bag/include/bolter/bag/replay_policy.hpp). Input: the
// deployment text, then optionally a NUL byte and the parameter file's text.
//
// Bad input: BagError with a message. Accepted deployments must be what the launcher accepts
// (parse_deployment), run only allow-listed services by their bolter-* name, and every argument
// that names a path must, once the launcher's placeholders are expanded, name the replay's
// parameter file or lie inside its run directory.
#include <unistd.h>
#include <yaml-cpp/exceptions.h>
#include <bolter/bag/bag_tools.hpp>
#include <bolter/bag/replay_policy.hpp>
#include <bolter/launcher/deployment.hpp>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"

namespace fs = std::filesystem;
namespace bb = bolter::bag;

namespace {

constexpr std::string_view kTarget = "replay_files";

// The replay's directory: only its parameter file exists (parse_deployment checks it does).
const fs::path& work() {
  static const fs::path dir = [] {
    const auto d = fs::temp_directory_path() / ("bolter-fuzz-replay-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::ofstream(d / "params.yaml") << "defaults: {}\n";
    std::atexit([] {  // not work(): that static is destroyed first
      std::error_code ec;
      fs::remove_all(
          fs::temp_directory_path() / ("bolter-fuzz-replay-" + std::to_string(::getpid())), ec);
    });
    return d;
  }();
  return dir;
}

void check_accepted(const std::string& yaml) {
  const auto dep_file = work() / "deployment.yaml";
  bolter::launcher::Deployment d;
  try {
    d = bolter::launcher::parse_deployment(yaml, dep_file);
  } catch (const bolter::launcher::DeploymentError& e) {
    bolter::fuzz::fail(kTarget, std::string("accepted, but the launcher refuses it: ") + e.what());
  }
  const auto run_dir = (work() / "run").string();
  const auto params = (work() / "params.yaml").string();
  for (const auto& p : d.processes) {
    if (p.service != "bolter-recorder" && !bb::replay_services().count(p.service))
      bolter::fuzz::fail(kTarget, "accepted a service off the allow-list: " + p.service);
    if (p.name.find('/') != std::string::npos)
      bolter::fuzz::fail(kTarget, "accepted a process name with a '/': " + p.name);
    if (p.service == "bolter-recorder") continue;  // the replay's own, built by check
    const std::map<std::string, std::string> values = {
        {"domain", "0"},
        {"mode", "lockstep"},
        {"params", params},
        {"run_dir", run_dir},
        {"vendor", p.vendor},
        {"name", p.name},
        {"joint", p.joint ? std::to_string(*p.joint) : ""},
        {"duration_s", "1"},
        {"ticks", "1000"},
        {"breakpoints", ""}};
    for (const auto& a : p.args) {
      std::string v;
      try {
        v = bolter::launcher::expand(a, values);
      } catch (const bolter::launcher::DeploymentError& e) {
        bolter::fuzz::fail(kTarget, std::string("accepted an unknown placeholder: ") + e.what());
      }
      if (v.find('/') == std::string::npos || v == params) continue;
      const fs::path norm = fs::path(v).lexically_normal();
      if (v.rfind(run_dir + "/", 0) != 0 || v.find("/../") != std::string::npos ||
          norm.string().rfind(run_dir + "/", 0) != 0)
        bolter::fuzz::fail(kTarget, "accepted a path outside the run directory: " + v);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  const auto deployment = input.substr(0, nul);
  try {
    const auto built = bb::trusted_replay_deployment(deployment, "fuzz", work() / "params.yaml",
                                                     {"--out", (work() / "replay.bag").string()});
    check_accepted(built.yaml);
  } catch (const bolter::recorder::BagError& e) {
    bolter::fuzz::expect_message(kTarget, e);
  } catch (const YAML::Exception& e) {
    bolter::fuzz::fail(kTarget, std::string("a raw yaml-cpp error escaped: ") + e.what());
  }
  if (nul != std::string_view::npos) {
    try {
      bb::check_stored_params(input.substr(nul + 1), "fuzz params");
    } catch (const bolter::recorder::BagError& e) {
      bolter::fuzz::expect_message(kTarget, e);
    } catch (const YAML::Exception& e) {
      bolter::fuzz::fail(kTarget, std::string("a raw yaml-cpp error escaped: ") + e.what());
    }
  }
  return 0;
}
