// A child process started by the orchestrator, with a line-oriented report pipe.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace bolter::bench {

class ChildProcess {
 public:
  struct Options {
    std::vector<std::string> argv;  // argv[0] is the program path
    int report_fd = 3;              // descriptor the child reports on (3, or 1 for stdout)
    bool stdin_pipe = false;        // true: write_line() feeds the child's stdin
    std::string log_path;           // the child's stdout/stderr (those not used for reports)
    int cpu = -1;                   // >= 0: pin the child (all its threads) to this CPU
  };

  explicit ChildProcess(const Options& opt);
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // Stops the child if it still runs (SIGTERM, then SIGKILL) and reaps it.
  ~ChildProcess();

  // Next report line, or nothing when the deadline passed or the child closed the pipe (eof()).
  std::optional<std::string> read_line(std::chrono::steady_clock::time_point deadline);
  bool eof() const { return eof_; }
  void write_line(const std::string& line);

  // Waits for the child to exit by itself until the deadline; its wait status, or nothing.
  std::optional<int> wait_until(std::chrono::steady_clock::time_point deadline);
  // SIGTERM, up to `grace` for an orderly exit, then SIGKILL. Returns the wait status.
  int stop(std::chrono::milliseconds grace);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int report_rd_ = -1;
  int stdin_wr_ = -1;
  bool eof_ = false;
  std::optional<int> status_;
  std::string buffer_;
};

// "exit 0", "exit 3", "signal 9" for a wait status.
std::string describe_wait_status(int status);

}  // namespace bolter::bench
