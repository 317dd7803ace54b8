#pragma once
// What bolter-bag's subcommands share (src/ only): exit codes, the progress display, the
// binaries a replay starts, and the subcommands' entry points (play.cpp, check_run.cpp,
// check_component.cpp, feed_changes.cpp).
#include <bolter/transport/transport.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/services/transport_profile.hpp"

namespace bolter::bag::cli {

constexpr int kExitDiverged = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitReplayFailed = 3;

// Progress on stderr: rewritten in place on a terminal, one line per step otherwise.
Progress progress_printer(const std::string& what, bool enabled);
using bag::slurp;  // bag_tools.hpp
// This binary (/proc/self/exe).
fs::path self_binary();
// A sibling binary of the build tree (build/tools/bag -> build/<relative>) or of an installed
// bin/, else `name` (from PATH).
std::string sibling_binary(const fs::path& build_relative, const std::string& name);

// ---------------------------------------------------------------- play (DDS)
struct PlayOptions {
  double rate = 1.0;
  double start_s = 0.0;
  double end_s = 0.0;  // 0 = to the end
  std::vector<std::string> topics;
  bool loop = false;
  bool reliable = false;  // every topic reliable, keep-all: a reliable reader misses nothing
  int wait_ms = 1500;
  bool progress = true;
  // Its view_rate_hz: the loop-rate streams' view topics are played as their writers write them.
  services::TransportProfile profile;
};
int play(const Recording& bag, transport::ParticipantOptions popts, const PlayOptions& o,
         const transport::ShutdownSignal& shutdown);

// ---------------------------------------------------------------- check
struct CheckOptions {
  double tolerance = 0.0;
  std::string params, deployment, work_dir, launcher;
  bool keep = false;
  bool progress = true;
};
int check(const Recording& bag, const CheckOptions& o);

// ---------------------------------------------------------------- one component
struct ComponentOptions {
  int joint = 0;
  double tolerance = 0.0;
  std::string params, controller, work_dir;
  int tick_timeout_ms = 2000;
  bool progress = true;
};
int check_component(const Recording& bag, const ComponentOptions& o);

// ---------------------------------------------------------------- feed-changes (DDS)
// Inside a replay run (check adds it to the replay deployment): the recording's parameter
// changes, each sent with at_tick = the tick it took effect at in the recording. The first
// change of every controller and shaper joint is staged before READY (so before tick 0); each
// later one is sent once its predecessor took effect. Runs until SIGTERM.
struct FeedOptions {
  int answer_timeout_ms = 20000;
};
int feed_changes(const Recording& bag, const transport::ParticipantOptions& popts,
                 const FeedOptions& o, const transport::ShutdownSignal& shutdown);

}  // namespace bolter::bag::cli
