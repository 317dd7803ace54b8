#pragma once

#include <chrono>

namespace bolter::transport {

// SIGINT/SIGTERM -> a flag every service loop can poll or wait on. Create exactly one, early in
// main() and before any thread is started (the handlers are process-wide); it restores the
// previous handlers when destroyed.
//
//   ShutdownSignal shutdown;
//   while (!shutdown.wait_for(100ms)) { ... }   // or shutdown.wait();
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  bool requested() const;
  // Blocks until a signal arrived (or request() was called).
  void wait() const;
  // True if shutdown was requested within the timeout.
  bool wait_for(std::chrono::nanoseconds timeout) const;
  // Triggers the same shutdown from code (e.g. a fatal error in a callback).
  void request();
  // The signal number that triggered the shutdown, 0 if none/by request().
  int signal_number() const;
};

}  // namespace bolter::transport
