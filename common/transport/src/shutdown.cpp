#include <bolter/transport/error.hpp>
#include <bolter/transport/shutdown.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

namespace bolter::transport {
namespace {

// Process-wide state: a signal handler can only touch globals. The self-pipe turns the signal
// into a readable fd, so any number of threads can wait on it with poll() and all wake up.
std::atomic<bool> g_active{false};
volatile sig_atomic_t g_signal = 0;
int g_pipe[2] = {-1, -1};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

void notify() {
  const char byte = 1;
  const ssize_t ignored = ::write(g_pipe[1], &byte, 1);  // async-signal-safe; pipe full = fine
  (void)ignored;
}

extern "C" void on_signal(int sig) {
  if (g_signal == 0) g_signal = sig;
  notify();
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  if (g_active.exchange(true)) throw Error("ShutdownSignal: only one may exist per process");
  if (::pipe2(g_pipe, O_CLOEXEC | O_NONBLOCK) != 0) {
    g_active = false;
    throw Error(std::string("ShutdownSignal: pipe2 failed: ") + std::strerror(errno));
  }
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = &on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &g_previous_int);
  sigaction(SIGTERM, &sa, &g_previous_term);
}

ShutdownSignal::~ShutdownSignal() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  ::close(g_pipe[0]);
  ::close(g_pipe[1]);
  g_pipe[0] = g_pipe[1] = -1;
  g_active = false;
}

bool ShutdownSignal::requested() const { return wait_for(std::chrono::nanoseconds(0)); }

void ShutdownSignal::wait() const {
  while (!wait_for(std::chrono::hours(1))) {
  }
}

bool ShutdownSignal::wait_for(std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left =
        std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                  deadline - std::chrono::steady_clock::now()));
    struct timespec ts {};
    ts.tv_sec = static_cast<time_t>(left.count() / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(left.count() % 1'000'000'000);
    struct pollfd pfd {
      g_pipe[0], POLLIN, 0
    };
    const int rc = ::ppoll(&pfd, 1, &ts, nullptr);
    if (rc > 0) return true;  // the byte stays in the pipe: every later wait returns at once
    if (rc == 0) return false;
    if (errno != EINTR) return false;
  }
}

void ShutdownSignal::request() { notify(); }

int ShutdownSignal::signal_number() const { return g_signal; }

}  // namespace bolter::transport
