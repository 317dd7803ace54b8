#pragma once
// What bolter-bag does with a recording, without DDS: the info report, CSV export and plot,
// the comparison of two recordings (replay checks), and the derivation of a replay run (the
// scenario of the recorded goals, the deployment with a recorder). `play` (DDS) lives in
// src/main.cpp over bolter::transport.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <bolter/msgs.hpp>

#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/bag_stats.hpp"

namespace bolter::bag {

namespace fs = std::filesystem;
using recorder::Recording;

// Progress of long work: (done, total) units.
using Progress = std::function<void(std::uint64_t, std::uint64_t)>;

// The whole file; BagError "PATH: cannot read".
std::string slurp(const fs::path& p);

// ---------------------------------------------------------------- info
// Human-readable: file, completeness, metadata, then one row per topic (type, count, rate,
// writers, missed samples) and the writers with gaps.
std::string format_info(const Recording& bag, const recorder::BagStats& stats);

// ---------------------------------------------------------------- export
struct ExportOptions {
  std::vector<std::string> fields;  // empty = every field; else these flat names, in this order
  std::optional<std::string> key;   // only this instance (e.g. "3" for joint 3)
};
// CSV: receive_s (from the first sample of the bag), source_ns, writer, then the fields.
// Returns the number of rows; throws BagError for an unknown topic, type or field.
std::uint64_t export_csv(const Recording& bag, const std::string& topic, std::ostream& out,
                         const ExportOptions& options = {}, const Progress& progress = {});
// Writes a gnuplot script plotting `fields` of the CSV against receive_s and runs gnuplot to
// make `png`; throws BagError if gnuplot is missing or fails.
void plot_csv(const fs::path& csv, const std::vector<std::string>& fields, const fs::path& png,
              const std::string& title);

// ---------------------------------------------------------------- compare
struct CompareOptions {
  // Topics compared, sample by sample, keyed by (instance key, header.tick).
  std::vector<std::string> topics = {"bolter/joint_state", "bolter/valve_command"};
  double tolerance = 0.0;  // 0 = exact (the text of every value must be identical)
  // Writer bookkeeping, not behaviour (a re-send renumbers the controllers' commands).
  std::set<std::string> ignored_fields = {"header.seq"};
  std::optional<std::string> key;  // only this instance (one-component replay: one joint)
};

struct Divergence {
  std::string topic;
  std::string key;
  std::uint64_t tick = 0;
  std::string field;
  std::string expected;
  std::string actual;
  double deviation = 0.0;  // |actual - expected|; infinity for non-numeric differences
};

struct CompareResult {
  std::uint64_t compared_samples = 0;
  std::uint64_t compared_values = 0;
  std::uint64_t divergent_values = 0;
  std::uint64_t missing = 0;          // in the expected recording, absent from the actual one
  std::uint64_t extra = 0;            // the other way round
  std::optional<Divergence> first;    // earliest tick (then topic order, then key)
  std::optional<Divergence> largest;  // largest numeric deviation (also when within tolerance)
  std::optional<std::string> first_missing;
  bool equal() const { return divergent_values == 0 && missing == 0 && extra == 0; }
};

CompareResult compare(const Recording& expected, const Recording& actual,
                      const CompareOptions& options, const Progress& progress = {});
std::string format_compare(const CompareResult& r, const CompareOptions& options);

// ---------------------------------------------------------------- replay run
struct ReplayPlan {
  std::string scenario;     // launcher scenario text
  std::uint64_t ticks = 0;  // the recorded run's length (joint-state ticks 0 .. ticks-1)
  std::size_t goals = 0;
};
// The recorded operator goals (bolter/goal, de-duplicated by goal_id, at their header.tick)
// as a launcher scenario ("expect-reject" when the recording shows the planner rejected it),
// ending where the recorded run ended. ts = the parameter file's sample time. A recording of
// several booms: every arm's goals ("T ARM: GOAL"), in the order of their goal ids (the
// launcher numbers them in the order it sends them, which the replay's launcher repeats).
ReplayPlan replay_plan(const Recording& bag, double ts);

// The booms a recording holds, from its topics' names (bolter/ARM/joint_state; catalogue.hpp),
// sorted; empty: a one-boom recording.
std::vector<std::string> recorded_arms(const Recording& bag);
// `topics` (plain names) as the recording of `arms` names them: each per-arm one once per arm.
std::vector<std::string> arm_topics(const std::vector<std::string>& topics,
                                    const std::vector<std::string>& arms);

// The recorded deployment rewritten for a replay: parameters from `params`, service paths and
// the geometry and transport profile files made absolute (relative to the original file's
// folder), any recorder replaced by one that records
// `recorder_args`. Throws BagError naming the problem.
std::string replay_deployment(const std::string& yaml_text, const fs::path& original_file,
                              const fs::path& params,
                              const std::vector<std::string>& recorder_args);

// The recording's deployment file (role "deployment") and first parameter file; throws
// BagError when the recording does not hold them.
recorder::FileRow recorded_file(const Recording& bag, const std::string& role);

// ---------------------------------------------------------------- clearance
// How close a two-boom recording's booms came: at every tick both booms' six joint states are
// recorded for, each boom's links (common/kinematics clearance.hpp) through the recorded
// geometry file's booms of the recorded arms' names (as the planner has them) and the least
// distance between the two booms' links. BagError when the recording holds no two booms, no
// geometry or parameter file, or no tick with both booms' every joint.
struct ClearanceResult {
  std::vector<std::string> arms;  // the two booms, sorted
  std::uint64_t ticks = 0;        // ticks compared
  double least_m = std::numeric_limits<double>::infinity();
  std::uint64_t tick = 0;  // where the least distance was
  int link_a = 0;          // arms[0]'s closest link (kinematics::LinkIndex)
  int link_b = 0;          // and arms[1]'s
  double sample_time_s = 0.0;
};
ClearanceResult recorded_clearance(const Recording& bag, const Progress& progress = {});
std::string format_clearance(const ClearanceResult& r);  // one line

// ---------------------------------------------------------------- parameter changes
enum class ChangeTarget { kController, kShaper, kPlant };
std::string_view to_string(ChangeTarget t);
// The service a change of `kind` goes to.
ChangeTarget target_of(msg::ParameterChangeKind kind);

// A parameter change a recorded service put into effect: its first CHANGE_ACCEPTED answer
// (ControllerStatus for gains and feed-forward, ShaperStatus for CHANGE_SHAPER, PlantStatus for
// CHANGE_LOAD) gives the tick, the recorded
// request (bolter/parameter_change, same joint and request id) the change itself; `request`
// carries at_tick = that tick, so that a replayed service staging it before that tick adopts it
// at the same tick boundary (both take a staged change over at the first tick >= at_tick).
struct EffectiveChange {
  ChangeTarget target = ChangeTarget::kController;
  int joint = 0;
  std::uint64_t tick = 0;
  msg::ParameterChange request;
};
// "parameter change 7 of joint 3's shaper"
std::string describe(const EffectiveChange& c);

// Every change the recorded services put into effect, by tick (none when the recording has no
// bolter/parameter_change). Throws BagError for a malformed sample, an answer whose request the
// recording lacks, or two changes of one service and joint at one tick. Without
// `with_requests` (a replay's recording, which holds the answers only) the requests are not
// read: each `request` holds its id, joint and at_tick only.
std::vector<EffectiveChange> effective_changes(const Recording& bag, bool with_requests = true);

// The controller changes of `joint` (effective_changes), by tick: check-component feeds each
// before that tick's inputs.
std::map<std::uint64_t, msg::ParameterChange> recorded_changes(const Recording& bag, int joint);

// The differences between the changes in effect in a recording and in its replay (matched by
// service, joint and request id), one line each; empty when every one took effect at the same
// tick.
std::vector<std::string> compare_changes(const std::vector<EffectiveChange>& expected,
                                         const std::vector<EffectiveChange>& actual);

// ---------------------------------------------------------------- check's planning step
struct CheckInputs {
  fs::path work;        // the replay's directory: params.yaml, scenario, replay.bag, run/
  fs::path params;      // --params (the user's file); empty: the recorded one
  fs::path deployment;  // --deployment (the user's file); empty: the recorded one, re-validated
  fs::path recorder_dds_config;  // the replay recorder's Cyclone file (trusted); empty: none
  fs::path feeder;  // bolter-bag, run as `feed-changes` when the recording holds changes
  std::vector<std::string> topics = CompareOptions{}.topics;
};
struct CheckPlan {
  fs::path params_file;       // what the replay's processes read ({params})
  std::string params_text;    // the recorded parameter file, to be written to params_file; empty
                              // when the user gave --params
  fs::path profile_file;      // the recorded transport profile, for the replay; empty: none
  std::string profile_text;   // to be written to profile_file
  fs::path geometry_file;     // the recorded boom geometry, for the replay; empty: none
  std::string geometry_text;  // to be written to geometry_file
  std::string deployment;     // the replay deployment (YAML)
  ReplayPlan replay;
  std::vector<EffectiveChange> changes;     // the recorded ones, fed into the replay run
  std::vector<std::string> compare_topics;  // CheckInputs::topics under the recording's names
};
// Everything `check` takes from the recording, validated, before anything is written or
// started: the mode, the parameter file (recorded, or the user's), every goal, joint state and
// valve command decoded, the deployment (the user's, or the recorded one rebuilt through
// replay_policy.hpp). Throws BagError (or config::ConfigError for a bad --params) naming the
// field.
CheckPlan plan_check(const Recording& bag, const CheckInputs& in);
// The recorded parameter file's content, checked (size, UTF-8, nesting, the parameter schema);
// throws BagError naming the file and the problem.
std::string checked_recorded_params(const Recording& bag);
// The same checks on a parameter file's text; `where` starts the message.
void check_stored_params(std::string_view content, const std::string& where);

}  // namespace bolter::bag
