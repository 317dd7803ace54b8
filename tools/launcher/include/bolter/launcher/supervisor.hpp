#pragma once
// Starts and supervises the processes of a deployment: each child runs in its own process group
// (so a signal reaches its helpers too) with stdout+stderr on a pipe that the supervisor reads
// line by line, prefixes with the process name and hands to a sink. A line starting with
// "READY" marks the child ready. Children die with the launcher (PR_SET_PDEATHSIG), and stop()
// sends SIGTERM, waits, then SIGKILLs what is left, so nothing outlives a launch.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bolter/launcher/deployment.hpp"

namespace bolter::launcher {

struct ChildSpec {
  std::string name;
  std::filesystem::path binary;
  std::vector<std::string> args;                         // argv[1..]
  std::vector<std::pair<std::string, std::string>> env;  // added to the launcher's environment
  bool wait_ready = true;
  RestartPolicy restart = RestartPolicy::kNever;
  int max_restarts = 3;
};

struct ChildEvent {
  enum class Kind { kReady, kExited, kRestarted };
  Kind kind;
  size_t index;
  pid_t pid = -1;     // the process this is about
  int exit_code = 0;  // kExited: exit status, or 128 + signal
  bool signaled = false;
  int signal = 0;
  bool restarting = false;  // kExited: the restart policy starts it again (kRestarted follows)
};

// CPU time (user + system, all threads) that a running process has used so far, from
// /proc/<pid>/stat (clock-tick resolution, 10 ms); nullopt if it is gone.
std::optional<double> process_cpu_seconds(pid_t pid);

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;
  using LineSink = std::function<void(const std::string& name, std::string_view line)>;

  explicit Supervisor(LineSink sink);
  ~Supervisor();  // stop() with a short timeout
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Starts a child; throws std::runtime_error naming the child if fork or exec fails.
  size_t start(ChildSpec spec);

  // Waits up to `timeout` for output or child exits, handles them, and returns what happened.
  // Restarts children per policy (a kRestarted event follows their kExited).
  std::vector<ChildEvent> poll(std::chrono::milliseconds timeout);

  // SIGTERM to every running child's group, wait up to timeout for all to exit, then SIGKILL.
  // Returns the names of the children that had to be killed.
  std::vector<std::string> stop(std::chrono::milliseconds timeout);

  size_t size() const { return children_.size(); }
  const std::string& name(size_t i) const { return children_[i].spec.name; }
  pid_t pid(size_t i) const { return children_[i].pid; }
  bool running(size_t i) const { return children_[i].pid > 0; }
  bool ready(size_t i) const { return children_[i].ready_at.has_value(); }
  std::optional<Clock::time_point> ready_at(size_t i) const { return children_[i].ready_at; }
  Clock::time_point started_at(size_t i) const { return children_[i].started_at; }
  int restarts(size_t i) const { return children_[i].restarts; }
  std::optional<int> exit_code(size_t i) const { return children_[i].exit_code; }
  // CPU time (user + system, all threads) of the child's finished runs, from wait4().
  double cpu_seconds(size_t i) const { return children_[i].cpu_s; }
  // The same plus what the running child has used so far (process_cpu_seconds).
  double cpu_seconds_so_far(size_t i) const;
  // True when every child with wait_ready has printed READY.
  bool all_ready() const;
  bool any_running() const;
  // Every pid ever started (for leak checks by tests).
  const std::vector<pid_t>& all_pids() const { return all_pids_; }

 private:
  struct Child {
    ChildSpec spec;
    pid_t pid = -1;
    int out_fd = -1;
    std::string partial;
    Clock::time_point started_at{};
    std::optional<Clock::time_point> ready_at;
    std::optional<int> exit_code;
    int restarts = 0;
    double cpu_s = 0.0;
  };
  void spawn(Child& c);
  void drain(Child& c, bool to_eof, std::vector<ChildEvent>& events, size_t index);
  void handle_line(Child& c, std::string_view line, std::vector<ChildEvent>& events, size_t index);

  LineSink sink_;
  std::vector<Child> children_;
  std::vector<pid_t> all_pids_;
};

// Describes a wait status as the shell would ("exit 3", "killed by SIGSEGV").
std::string describe_exit(int exit_code, bool signaled, int signal);

}  // namespace bolter::launcher
