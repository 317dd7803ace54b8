#include "options.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <bolter/app/run_names.hpp>
#include <bolter/config/params.hpp>
#include <bolter/kinematics/clearance.hpp>
#include <bolter/log/log.hpp>
#include <bolter/transport/cli.hpp>
#include <chrono>

#include "bolter/launcher/host_config.hpp"
#include "bolter/launcher/netns.hpp"
#include "isolation.hpp"

namespace bolter::launch_cli {

namespace fs = std::filesystem;
namespace bl = bolter::launcher;

namespace {

// True when `address` is assigned to the interface `ifname` of this machine (network namespace).
bool address_on_interface(const std::string& address, const std::string& ifname) {
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return false;
  bool found = false;
  for (auto* a = list; a; a = a->ifa_next) {
    if (!a->ifa_addr || a->ifa_addr->sa_family != AF_INET || ifname != a->ifa_name) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if (::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text) && address == text) found = true;
  }
  ::freeifaddrs(list);
  return found;
}

// runs/<deployment>-<UTC>/ (a -N suffix if two runs start within a second), and runs/latest
// pointing at it.
fs::path make_record_dir(const fs::path& runs, const std::string& deployment_name) {
  fs::create_directories(runs);
  const auto base = fmt::format("{}-{}", deployment_name,
                                bolter::app::utc_stamp(std::chrono::system_clock::now(),
                                                       bolter::app::StampResolution::kSeconds));
  fs::path dir = runs / base;
  for (int n = 2; !fs::create_directory(dir); ++n) dir = runs / fmt::format("{}-{}", base, n);
  const auto latest = runs / "latest";
  const auto tmp = runs / fmt::format(".latest-{}", ::getpid());
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_directory_symlink(dir.filename(), tmp);
  fs::rename(tmp, latest);  // atomic: a reader sees the old or the new run, never none
  return dir;
}

}  // namespace

void add_options(CLI::App& app, Options& opt, std::string& deployment) {
  app.add_option("deployment", deployment, "Deployment file (deploy/deployments/*.yaml)")
      ->required();
  app.add_option("--scenario", opt.scenario, "Scenario file of timed operator goals");
  app.add_option("--plot", opt.plot, "Write a plot of the run (PNG, gnuplot pngcairo)");
  app.add_option("--run-dir", opt.run_dir, "Directory for recordings (default: a temporary one)");
  app.add_flag("--keep-run-dir", opt.keep_run_dir, "Keep the temporary run directory");
  app.add_flag("--keep-going", opt.keep_going,
               "A process that crashes (and has no restart policy) is reported and the run goes "
               "on to its end, which then fails (fault tests: what do the others do?)");
  app.add_option("--bin-dir", opt.bin_dirs,
                 "Where to look for service binaries (repeatable; "
                 "default: the build tree this launcher belongs to)");
  app.add_option("--duration", opt.duration_s, "Without a scenario: run this long (simulated s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--goal-timeout", opt.goal_timeout_s, "Seconds to wait for a goal's status")
      ->check(CLI::PositiveNumber);
  app.add_option("--stall-timeout", opt.stall_timeout_s,
                 "Fail when the plant's tick does not advance for this many seconds")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quiet", opt.quiet,
               "Show only the READY, SUMMARY, warning and error lines of the processes");
  app.add_flag("--check", opt.check_only, "Validate the deployment and scenario, start nothing");
  app.add_option("--host", opt.host,
                 "Start only this host's share of a multi-host deployment (its 'hosts' entry), "
                 "in this network namespace, with unicast DDS configurations for that host");
  app.add_option("--pki", opt.pki,
                 "PKI directory of a secured deployment (tools/security/bolter-pki.sh; default: "
                 "the deployment's security: pki)");
  app.add_option("--netns", opt.netns,
                 "Run in a named network namespace (ip netns) that other tools can join with "
                 "`bolter-launch attach NAME -- CMD`; deleted when the run ends");
  app.add_flag("--no-netns", opt.no_netns,
               "Run on this host's network with the loopback DDS configuration (all traffic on "
               "127.0.0.1); other tools join with `bolter-launch attach --no-netns -- CMD`");
  app.add_option("--runs-dir", opt.runs_dir,
                 "Where the deployment's recorder writes: DIR/<deployment>-<UTC time>/, and "
                 "DIR/latest points at the newest")
      ->capture_default_str();
  app.add_flag("--no-record", opt.no_record, "Do not start the deployment's recorder");
  app.footer(
      "Subcommand: bolter-launch attach NAME [--] CMD [ARGS...] runs CMD in the namespace of a "
      "running --netns NAME system (attach --help).");
}

bool check_option_combinations(const Options& opt) {
  if (!opt.netns.empty() && (opt.no_netns || !opt.host.empty())) {
    spdlog::error("--netns cannot be combined with {}", opt.no_netns ? "--no-netns" : "--host");
    return false;
  }
  if (!opt.netns.empty() && !bl::valid_netns_name(opt.netns)) {
    spdlog::error("--netns '{}': use 1 to 32 letters, digits, '_', '-' or '.'", opt.netns);
    return false;
  }
  return true;
}

namespace {

// The scenario's bolting plans, every hole checked through the IK of the boom that drills it
// (the geometry file's boom of that name: the planner's --geometry, relative to the working
// directory the processes inherit) and the parameter file's limits, before anything starts.
std::map<std::string, bolter::bolting::Plan> load_checked_plans(const bl::Scenario& sc,
                                                                const bl::Deployment& dep) {
  // The planner's geometry and the booms it plans for: its --arms, or its one --arm.
  std::string geometry, planner_arm;
  std::vector<std::string> planner_arms;
  for (const auto& p : dep.processes) {
    if (fs::path(p.service).filename() != "bolter-planner") continue;
    for (std::size_t i = 0; i + 1 < p.args.size(); ++i) {
      if (p.args[i] == "--geometry")
        geometry = p.args[i + 1] == "{geometry}" ? dep.geometry.string() : p.args[i + 1];
      if (p.args[i] == "--arm") planner_arm = p.args[i + 1];
      if (p.args[i] == "--arms")  // CLI11's list: "a,b" and repeated options alike
        for (std::size_t at = 0, comma = 0; comma != std::string::npos; at = comma + 1) {
          comma = p.args[i + 1].find(',', at);
          planner_arms.push_back(p.args[i + 1].substr(at, comma - at));
        }
    }
  }
  std::map<std::string, bolter::bolting::Plan> plans;
  std::optional<bolter::kinematics::Geometry> file;  // read at the first plan line
  for (const auto& step : sc.steps) {
    if (step.plan.empty()) continue;
    const auto where = fmt::format("{}:{}", sc.file.string(), step.line);
    if (dep.mode != bl::Mode::kLockstep)
      throw bl::ScenarioError(where +
                              ": a plan line needs a lockstep deployment (bolter-console "
                              "runs bolting plans in real time)");
    if (dep.params.empty())
      throw bl::ScenarioError(where + ": a plan needs the deployment's parameter file (params)");
    if (geometry.empty())
      throw bl::ScenarioError(where +
                              ": a plan needs tool-space goals: the deployment's planner "
                              "runs without --geometry FILE");
    if (!step.arm.empty() &&
        std::find(planner_arms.begin(), planner_arms.end(), step.arm) == planner_arms.end())
      throw bl::ScenarioError(fmt::format("{}: no planner runs boom '{}' (--arms {})", where,
                                          step.arm, fmt::join(planner_arms, ",")));
    try {
      bolter::bolting::Plan plan = bolter::bolting::load_plan(step.plan.string());
      if (!file) file = bolter::kinematics::load_geometry(geometry);
      // The boom that drills it: the line's arm, or a one-boom machine's (the planner's --arm,
      // or the geometry's first boom). A plan names the boom it was drawn up for.
      const std::string name =
          bolter::kinematics::boom_placement(*file, step.arm.empty() ? planner_arm : step.arm).name;
      if (plan.boom != name)
        throw bl::ScenarioError(fmt::format(
            "the plan is for the {} boom (its 'boom' key), the line runs it on the {} boom",
            plan.boom, name));
      const bolter::kinematics::Boom boom(
          bolter::kinematics::boom_geometry(*file, name),
          bolter::kinematics::load_joint_limits(dep.params.string()));
      bolter::bolting::check(plan, boom);
      plans.emplace(step.arm, std::move(plan));
    } catch (const std::exception& e) {
      throw bl::ScenarioError(fmt::format("{}: {}", where, e.what()));
    }
  }
  return plans;
}

}  // namespace

std::optional<Prepared> prepare(Options& opt) {
  // Validate everything before any process (or namespace) exists.
  Prepared out;
  auto& dep = out.dep;
  auto& scenario = out.scenario;
  auto& ts = out.ts;
  auto& has_plant = out.has_plant;
  try {
    dep = bl::parse_deployment_file(opt.deployment);
    has_plant = std::any_of(dep.processes.begin(), dep.processes.end(), [](const auto& p) {
      return fs::path(p.service).filename() == "bolter-plant-emulator";
    });
    if (!opt.host.empty()) {
      dep = bl::for_host(dep, opt.host);
      const auto& h = bl::find_host(dep, opt.host);
      // The host's address must be here: guards against starting B's share on the wrong
      // computer (or in a namespace where its traffic could go anywhere).
      if (!address_on_interface(h.address, h.interface))
        throw bl::DeploymentError(fmt::format(
            "{}: host '{}': address {} is not assigned to interface '{}' here (is this computer "
            "{}?)",
            opt.deployment.string(), h.name, h.address, h.interface, h.name));
    }
    if (!opt.pki.empty() && !dep.security)
      throw bl::DeploymentError(fmt::format(
          "{}: --pki given but the deployment has no 'security' section", opt.deployment.string()));
    if (dep.security) {
      // Every identity's files must exist before anything starts.
      const bl::Host* h = opt.host.empty() ? nullptr : &bl::find_host(dep, opt.host);
      bl::host_dds(dep, h, "/nonexistent",
                   opt.pki.empty() ? std::nullopt : std::optional<fs::path>(fs::absolute(opt.pki)),
                   true);
      if (!opt.pki.empty()) opt.pki = fs::absolute(opt.pki);
    }
    std::vector<std::string> joint_names;  // jog by name in the scenario
    if (!dep.params.empty()) {
      const auto params = bolter::config::load_params(dep.params.string());
      ts = params.sample_time_s();
      for (const auto& j : params.joints) joint_names.push_back(j.name);
      try {  // the services would each refuse it at start
        bolter::services::view_period_ticks(dep.profile, ts);
      } catch (const bolter::services::ProfileError& e) {
        throw bl::DeploymentError(fmt::format("{}: {} (params {})", opt.deployment.string(),
                                              e.what(), dep.params.string()));
      }
    }
    if (!opt.scenario.empty()) {
      scenario = bl::parse_scenario_file(opt.scenario, joint_names);
      std::vector<std::string> arms;
      for (const auto& a : dep.arms) arms.push_back(a.name);
      bl::check_arms(*scenario, arms);
    }
    if (scenario && scenario->has_plan()) out.plans = load_checked_plans(*scenario, dep);
    if (opt.no_record)
      std::erase_if(dep.processes, [](const bl::ProcessSpec& p) {
        return fs::path(p.service).filename() == "bolter-recorder";
      });
    if (opt.bin_dirs.empty()) opt.bin_dirs = default_bin_dirs();
    bl::resolve_binaries(dep, opt.bin_dirs);
  } catch (const bl::DeploymentError& e) {
    spdlog::error("{}", e.what());
    return std::nullopt;
  } catch (const bl::ScenarioError& e) {
    spdlog::error("{}", e.what());
    return std::nullopt;
  } catch (const bolter::config::ConfigError& e) {
    spdlog::error("parameter file {}:\n{}", dep.params.string(), e.what());
    return std::nullopt;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return std::nullopt;
  }
  return out;
}

bool make_run_dirs(Options& opt, const bl::Deployment& dep) {
  if (opt.run_dir.empty()) {
    std::string tmpl = (fs::temp_directory_path() / "bolter-run-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) {
      spdlog::error("cannot create a run directory in {}", fs::temp_directory_path().string());
      return false;
    }
    opt.run_dir = tmpl;
  } else {
    std::error_code ec;
    fs::create_directories(opt.run_dir, ec);
    if (ec) {
      spdlog::error("--run-dir '{}': cannot create it: {}", opt.run_dir.string(), ec.message());
      return false;
    }
    opt.run_dir = fs::absolute(opt.run_dir);
    opt.keep_run_dir = true;
  }
  const bool records = std::any_of(dep.processes.begin(), dep.processes.end(), [](const auto& p) {
    return std::any_of(p.args.begin(), p.args.end(), [](const std::string& a) {
      return a.find("{record_dir}") != std::string::npos;
    });
  });
  if (records) {
    try {
      opt.record_dir = make_record_dir(opt.runs_dir, dep.name);
    } catch (const std::exception& e) {
      spdlog::error("--runs-dir '{}': cannot create the run's recording directory: {}",
                    opt.runs_dir.string(), e.what());
      return false;
    }
  }
  return true;
}

}  // namespace bolter::launch_cli
