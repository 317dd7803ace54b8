#pragma once
// `bolter-analyze identify RUN.bag --joint N`: eq. 1's parameters of one joint estimated from a
// recording's JointState samples (bolter::identification).
#include <optional>
#include <string>
#include <vector>

#include "bolter/identification/identify.hpp"
#include "commands.hpp"

namespace bolter::analyze {

struct IdentifyOptions {
  std::string bag;
  std::string joint;              // id 1..6
  std::optional<std::string> ts;  // sample time, s; default: the recorded parameter file's
  // "wcg=RAD_S,pm=DEG[,shaper=TYPE]": tune an FO-PD (section 3) and a shaper (default zvd) on
  // the identified plant and print the parameter-file change.
  std::optional<std::string> retune;
};

// One joint's record from a bag: y[k] = position at tick k; u[k] = the valve opening held over
// tick k -> k+1, which the emulator (and a valve driver) reports as spool_position of the state
// at tick k+1. The longest run of consecutive ticks is used. Throws SpecError / BagError.
struct BagRecord {
  identification::Record record;
  std::uint64_t first_tick = 0;
  std::size_t gaps = 0;   // missing ticks outside the run used
  std::string ts_source;  // "--ts" or the parameter file's path in the bag
};
BagRecord record_from_bag(const std::string& bag, int joint, const std::optional<double>& ts);

CommandResult run_identify(const IdentifyOptions& opt);

}  // namespace bolter::analyze
