#pragma once
// A deployment file says which processes make up a running system on this host: which service
// binary each one runs, with which arguments, on which DDS vendor, and how the launcher treats
// it (wait for READY, restart policy). Parsing validates everything up front so that a typo
// stops the launch before any process starts, with a message that names the file, the entry
// and the problem.
//
//   name: local                 # label for reports
//   domain: 0                   # DDS domain id, 0..232
//   mode: lockstep              # lockstep | realtime (passed to processes as {mode})
//   vendor: cyclone             # default vendor: fast | cyclone
//   params: ../params/default.yaml   # parameter file ({params}); relative to this file
//   geometry: ../params/boom-geometry.yaml   # the boom's geometry ({geometry}); relative to
//                               # this file; the recorder stores it for replays
//   transport_profile: ../profiles/default.yaml   # the transport profile every process reads
//                               # ({profile}; common/service/README.md); validated here
//   ready_timeout_s: 20         # every process must print READY within this
//   shutdown_timeout_s: 3       # SIGTERM, then SIGKILL after this
//   common_args: [--params, "{params}"]   # before every process's own args (this default
//                                        # when params is given, else none; and
//                                        # --profile "{profile}" with a transport_profile)
//   processes:
//     - name: plant               # unique
//       service: bolter-plant-emulator   # binary name (searched) or a path
//       args: [--mode, "{mode}"]
//       vendor: fast              # optional override
//       wait_ready: true          # default true
//       restart: never            # never | on-failure | always (supervision policy)
//       joints: [1, 2, 3]         # optional: one process per joint, {joint} substituted
//       arms: all                 # optional, with an arms section: one process per arm (all,
//                                 # or a list of names), {arm} substituted, {params} its own
//       host: B                   # with a hosts section: the onboard computer it runs on
//
// A machine with several booms (catalogue.hpp, arms): an `arms` list names each boom and its
// parameter file; a per-arm process gets the arm's name as {arm} (its name must hold it) and
// runs with --arm ARM (its per-arm topics bolter/ARM/...), which the launcher adds.
//
//   arms:
//     - {name: right, params: ../params/joints.yaml}
//     - {name: left, params: ../params/joints-left.yaml}   # params: default the top-level's
//
// Several onboard computers (deploy/README.md): a `hosts` list names each computer, its address
// and network interface, its default vendor, and which one is the console host (its launcher
// drives the scenario); every process then names its host. `bolter-launch FILE --host B` starts
// B's share only, with unicast DDS configurations generated for B (host_config.hpp).
//
//   hosts:
//     - {name: A, address: 10.77.0.1, interface: eth0, vendor: fast, console: true}
//     - {name: B, address: 10.77.0.2, interface: eth0}
//   security: {pki: ../pki, protection: encrypt}   # optional: DDS Security (encrypt | sign)
//
// Every process gets BOLTER_DDS_VENDOR=<its vendor> and BOLTER_DDS_DOMAIN=<domain> in its
// environment (the transport's defaults for --dds-vendor / --dds-domain).
// Placeholders in name/args/common_args: {joint} {arm} {vendor} {domain} {mode} {params}
// {geometry} {profile} {name}
// {run_dir} {duration_s} {ticks} {breakpoints} (the last four come from the launcher at run time).
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <bolter/services/transport_profile.hpp>

namespace bolter::launcher {

class DeploymentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class RestartPolicy { kNever, kOnFailure, kAlways };
enum class Mode { kLockstep, kRealtime };

struct ProcessSpec {
  std::string name;               // unique, after {joint} substitution
  std::string service;            // as written in the file
  std::filesystem::path binary;   // resolved absolute path (empty until resolve_binaries)
  std::vector<std::string> args;  // common_args + args, placeholders not yet expanded
  std::string vendor;             // "fast" | "cyclone"
  std::optional<int> joint;       // set for per-joint expansions
  std::string arm;                // set for per-arm expansions (and --arm ARM in args)
  std::filesystem::path params;   // the parameter file of {params}: its arm's, or the top-level
  std::string host;               // with a hosts section: the host it runs on
  // Per-joint entries: name and args before {joint} substitution (systemd templates).
  std::string name_pattern;
  std::vector<std::string> arg_patterns;
  bool wait_ready = true;
  RestartPolicy restart = RestartPolicy::kNever;
};

// One boom of a machine with several.
struct Arm {
  std::string name;              // catalogue.hpp's arm_name_error() accepts it
  std::filesystem::path params;  // absolute; the deployment's when the entry names none
};

// One onboard computer of a multi-host deployment.
struct Host {
  std::string name;
  std::string address;    // IPv4, dotted quad
  std::string interface;  // the network interface DDS is bound to
  std::string vendor;     // default vendor of its processes and of its launcher's participant
  bool console = false;   // its launcher drives the scenario (exactly one host)
};

struct Deployment {
  std::filesystem::path file;
  std::string name;
  int domain = 0;
  Mode mode = Mode::kLockstep;
  std::string vendor = "cyclone";
  std::filesystem::path params;                // absolute, empty when not given
  std::filesystem::path geometry;              // absolute, empty when not given
  std::filesystem::path transport_profile;     // absolute, empty when not given
  bolter::services::TransportProfile profile;  // its content (the defaults when not given)
  double ready_timeout_s = 20.0;
  double shutdown_timeout_s = 3.0;
  std::vector<Host> hosts;  // empty: a single-host deployment
  std::vector<Arm> arms;    // empty: a one-boom machine (plain topic names)
  // DDS Security (tools/security): every participant authenticates with its identity (the
  // process name; the launcher is "console" or "monitor.<host>"), under the governance variant
  // `protection` (encrypt: control topics encrypted; sign: authenticated, in clear).
  struct Security {
    std::filesystem::path pki;  // absolute; empty = must come from bolter-launch --pki
    std::string protection = "encrypt";
  };
  std::optional<Security> security;
  std::vector<ProcessSpec> processes;
};

// The host called `name`; throws DeploymentError naming the known hosts.
const Host& find_host(const Deployment& d, const std::string& name);

// The share of one host: its processes only. Throws DeploymentError when the deployment has no
// hosts section or does not know the host.
Deployment for_host(const Deployment& d, const std::string& name);

// Parses and validates; throws DeploymentError naming file, entry and problem.
Deployment parse_deployment_file(const std::filesystem::path& file);
// Same from text (file is used for messages and to resolve relative paths).
Deployment parse_deployment(const std::string& yaml_text, const std::filesystem::path& file);

// Finds each process's binary: a service containing '/' is a path (relative to the deployment
// file); otherwise it is searched in search_dirs (each dir, then each dir's immediate
// subdirectories' children up to depth 2, e.g. build/services/shaper/bolter-shaper).
// Throws DeploymentError naming the process, the service and where it looked.
void resolve_binaries(Deployment& d, const std::vector<std::filesystem::path>& search_dirs);
// The executable `name` in one of `search_dirs` or up to two levels below it (a build tree:
// build/<area>/<component>/<binary>), first in sorted order; nullopt when there is none.
std::optional<std::filesystem::path> find_binary(
    const std::string& name, const std::vector<std::filesystem::path>& search_dirs);

// Expands the placeholders of one argument. Unknown placeholders throw DeploymentError.
std::string expand(const std::string& text, const std::map<std::string, std::string>& values);

const char* to_string(Mode m);
const char* to_string(RestartPolicy p);

}  // namespace bolter::launcher
