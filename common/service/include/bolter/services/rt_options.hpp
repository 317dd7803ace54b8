#pragma once
// Real-time habits shared by the services: CPU affinity, SCHED_FIFO priority and memory locking,
// applied to the calling thread before the DDS participant exists (its threads inherit affinity
// and scheduling policy). Each is applied when the system permits it and reported when not, so a
// service runs everywhere and says what it got.
//
//   --cpu N            pin to CPU N (0-based, must exist)
//   --rt-priority P    SCHED_FIFO priority 1..99 (needs CAP_SYS_NICE / an rtprio limit)
//   --mlockall         mlockall(MCL_CURRENT | MCL_FUTURE) (needs CAP_IPC_LOCK / memlock limit)
//
// Do not combine --rt-priority with --cpu on a saturated 2-core machine: RT throttling then
// stalls the loop for tens of ms (the kernel withholds the CPU from real-time threads for the
// last 50 ms of every second by default, and the pinned DDS threads wait behind them).
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace bolter::services {

struct RtOptions {
  std::optional<int> cpu;
  std::optional<int> rt_priority;
  bool mlockall = false;
};

// Adds --cpu, --rt-priority and --mlockall (range-checked by CLI11).
void add_rt_options(CLI::App& app, RtOptions& options);

struct RtReport {
  std::vector<std::string> applied;  // e.g. "cpu 1", "SCHED_FIFO 20", "mlockall"
  std::vector<std::string> refused;  // e.g. "SCHED_FIFO 20: Operation not permitted"
};

// Applies the options to the calling thread; never throws.
RtReport apply_rt_options(const RtOptions& options);

// One line for the service's start-up log: "rt: applied cpu 1; refused mlockall: ...", or
// "rt: defaults" when nothing was asked.
std::string describe(const RtReport& report);

}  // namespace bolter::services
