// The floor loops of bolter-bench-loop: a minimal hand-written closed loop of the system's shape
// (one plant process, six controller processes) with no project code on the data path, so the
// lockstep and real-time benchmarks can put the project beside what the middleware alone allows.
//
// Shape, as the project's (services/README.md): the plant publishes joint j's state of tick k on
// its own topic "bolter/joint_state/j"; controller j computes a PD command from its listener and
// writes it to the keyed "bolter/valve_command"; the plant
//   lockstep  steps once it holds all six commands for tick k and publishes tick k+1 from the
//             command listener (no thread hop), re-sending tick k if nothing moved for 20 ms;
//   realtime  steps at every 1/rate deadline with the newest commands, whether or not they came.
// The transports (UDP sockets, Cyclone C API, Fast DDS C++ API) only move the samples; this file
// holds everything that is the same for all of them.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace bolter::bench::loop {

inline constexpr int kJoints = 6;

struct Config {
  std::string role;             // "plant" | "controller"
  std::string backend;          // "udp" | "cyclone" | "fast"
  int joint = 0;                // controller: 1..6
  std::string mode;             // "lockstep" | "realtime"
  bool reliable = false;        // DDS: reliable instead of best-effort (keep-last 1, volatile)
  int domain = 0;               // DDS domain
  int udp_port = 17400;         // UDP: the plant listens here, controller j on udp_port + j
  std::uint64_t warmup = 2000;  // ticks before the measured window
  std::uint64_t ticks = 20000;  // measured ticks
  double rate_hz = 1000.0;      // realtime pacing
  int match_timeout_ms = 15000;
  int resend_ms = 20;
};

// What the plant's transport provides. publish() may be called from the command listener thread.
class PlantTransport {
 public:
  virtual ~PlantTransport() = default;
  virtual bool matched() = 0;  // its six state writers and its command reader all matched
  virtual void publish(std::uint64_t tick, const std::array<double, kJoints>& q) = 0;
};

// The controller's law: a PD on the position error towards a fixed target. The numbers only keep
// the loop's values finite and moving; the cost per tick is negligible next to the messages.
double controller_command(int joint, double position);

// The plant's tick logic. on_command is called from the transport's receive thread.
class Plant {
 public:
  explicit Plant(const Config& cfg);
  void attach(PlantTransport* t) { transport_ = t; }
  void on_command(int joint, std::uint64_t tick, double u);
  // Runs until the measured ticks are done or `stop` says so; returns the report line
  // "RESULT key=value ...".
  std::string run(const std::function<bool()>& stop);

 private:
  void step_and_publish_locked(std::uint64_t next_tick);
  std::string run_lockstep(const std::function<bool()>& stop);
  std::string run_realtime(const std::function<bool()>& stop);

  const Config cfg_;
  PlantTransport* transport_ = nullptr;
  // Lockstep state, guarded by lock_ (the listener steps, the re-send watchdog re-publishes).
  std::atomic<std::uint64_t> tick_{0};
  std::array<std::uint64_t, kJoints> have_{};  // tick of the command held per joint (+1; 0: none)
  std::array<double, kJoints> u_{};
  std::array<double, kJoints> q_{}, dq_{};
  std::atomic_flag lock_ = ATOMIC_FLAG_INIT;
  std::atomic<std::int64_t> window_start_ns_{0};
  std::atomic<std::int64_t> window_end_ns_{0};
  std::uint64_t resends_ = 0;
  // Real time: per-tick slots (ring) to time late commands too.
  static constexpr std::size_t kRing = 64;
  struct Slot {
    std::atomic<std::uint64_t> tick{~0ull};
    std::atomic<std::int64_t> publish_ns{0};
    std::atomic<int> count{0};
    std::atomic<std::int64_t> complete_ns{0};
  };
  std::array<Slot, kRing> slots_;
  std::array<std::atomic<double>, kJoints> latest_u_{};
  std::vector<std::int64_t> latencies_ns_;  // filled by the main thread when a slot retires
};

std::int64_t monotonic_ns();

// The backends (each in its own translation unit: the vendors' generated headers clash).
std::unique_ptr<PlantTransport> make_udp_plant(const Config& cfg, Plant& plant);
void run_udp_controller(const Config& cfg, const std::function<bool()>& stop);
std::unique_ptr<PlantTransport> make_cyclone_plant(const Config& cfg, Plant& plant);
void run_cyclone_controller(const Config& cfg, const std::function<bool()>& stop);
std::unique_ptr<PlantTransport> make_fast_plant(const Config& cfg, Plant& plant);
void run_fast_controller(const Config& cfg, const std::function<bool()>& stop);

}  // namespace bolter::bench::loop
