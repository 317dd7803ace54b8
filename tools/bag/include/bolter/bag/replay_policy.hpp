#pragma once
// What `bolter-bag check` takes from a recording to build its replay run: data, never programs.
//
// A recording may come from another machine, so the deployment stored in it is untrusted. The
// replay deployment is built anew from what that file names, re-validated against an
// allow-list: every process a known service by its bolter-* name (the launcher resolves it in
// its own binary directory), every argument an option that service is known to take, with a
// value of the option's kind; a path only inside the replay's run directory ({run_dir}/...);
// the parameter file only as {params} (the replay's own copy), the transport profile only as the
// replay's own copy of the recorded one. Anything else is refused before
// anything starts, with a message naming the field.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace bolter::bag {

enum class ArgKind {
  kFlag,      // no value
  kNumber,    // 0, 12, 0.5, 1e-3, or {joint} {ticks} {duration_s} {domain}
  kNumbers,   // comma-separated numbers ("1,2,3", "0,1500"), or {breakpoints} {joint}
  kName,      // [A-Za-z0-9_.-], not starting with '-' or '.', or {mode} {vendor} {name}
  kRunPath,   // {run_dir}/a/b.csv: relative inside the run directory, no '..'
  kParams,    // exactly {params}
  kProfile,   // exactly {profile}
  kGeometry,  // exactly {geometry}
  kArms,      // comma-separated arm names (catalogue.hpp's rule), or {arm}
};

// The options `check` may pass to each service it runs (the recorder is replaced by its own).
const std::map<std::string, std::map<std::string, ArgKind>>& replay_services();

// Limits on what a recording may hold for a replay.
inline constexpr std::size_t kMaxStoredFileBytes = 1 << 20;  // deployment or parameter file
inline constexpr std::size_t kMaxFieldBytes = 256;           // one scalar of the deployment
inline constexpr std::size_t kMaxProcesses = 64;
// yaml-cpp parses nested flow collections ([[[...]]]) by recursion: a deep one would exhaust the
// stack, so stored YAML deeper than this is refused before it is parsed.
inline constexpr std::size_t kMaxYamlNesting = 32;

// True when `text` is well-formed UTF-8 (no overlong forms, surrogates or values > U+10FFFF).
bool valid_utf8(std::string_view text);
// The deepest nesting of '[' and '{' in `text` (quotes not considered: an upper bound).
std::size_t flow_nesting(std::string_view text);
// `text` for a terminal: control characters and bytes that are not UTF-8 as \xNN, at most
// `max_bytes` of it (then "... (N bytes)"); newlines kept when keep_newlines.
std::string printable(std::string_view text, std::size_t max_bytes = 4096,
                      bool keep_newlines = false);

struct ReplayDeployment {
  std::string yaml;  // the launcher's deployment file
  bool mixed_vendors = false;
};

// The replay deployment built from an untrusted stored deployment (`where` names it in
// messages, e.g. "run.bag: stored deployment 'a.yaml'"): only what the allow-list admits, the
// parameter file `params`, every recorder dropped and one recording `recorder_args` added.
// A stored deployment that names a transport_profile gets `profile` instead (the replay's copy
// of the recorded profile; empty = the recording holds none, which is refused), and one that
// names a geometry gets `geometry` (the replay's copy of the recorded geometry file) likewise.
// Throws BagError "<where>: <field>: <problem>".
ReplayDeployment trusted_replay_deployment(std::string_view yaml_text, const std::string& where,
                                           const std::filesystem::path& params,
                                           const std::vector<std::string>& recorder_args,
                                           const std::filesystem::path& profile = {},
                                           const std::filesystem::path& geometry = {});

}  // namespace bolter::bag
