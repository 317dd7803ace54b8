#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace bolter::bench {

namespace {

[[noreturn]] void fail(const char* what) {
  throw std::system_error(errno, std::generic_category(), what);
}

int remaining_ms(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  return left.count() < 0 ? 0 : static_cast<int>(left.count());
}

}  // namespace

ChildProcess::ChildProcess(const Options& opt) {
  int report[2];
  int input[2] = {-1, -1};
  if (::pipe2(report, O_CLOEXEC) != 0) {
    fail("pipe2");
  }
  if (opt.stdin_pipe && ::pipe2(input, O_CLOEXEC) != 0) {
    fail("pipe2");
  }
  const int log_fd = ::open(opt.log_path.empty() ? "/dev/null" : opt.log_path.c_str(),
                            O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    fail("open child log");
  }
  std::vector<char*> args;
  args.reserve(opt.argv.size() + 1);
  for (const auto& a : opt.argv) {
    args.push_back(const_cast<char*>(a.c_str()));
  }
  args.push_back(nullptr);

  pid_ = ::fork();
  if (pid_ < 0) {
    fail("fork");
  }
  if (pid_ == 0) {
    // Child: only async-signal-safe calls until exec. dup2 clears FD_CLOEXEC on the copies.
    const int null_fd = ::open("/dev/null", O_RDONLY);
    ::dup2(opt.stdin_pipe ? input[0] : null_fd, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::dup2(report[1], opt.report_fd);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (opt.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(opt.cpu, &set);
      if (::sched_setaffinity(0, sizeof set, &set) != 0) {
        const char msg[] = "bolter-bench-rtt: sched_setaffinity failed\n";
        (void)!::write(2, msg, sizeof msg - 1);
        ::_exit(126);
      }
    }
    ::execv(args[0], args.data());
    const char msg[] = "bolter-bench-rtt: exec failed\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(log_fd);
  ::close(report[1]);
  report_rd_ = report[0];
  if (opt.stdin_pipe) {
    ::close(input[0]);
    stdin_wr_ = input[1];
  }
}

ChildProcess::~ChildProcess() {
  if (!status_) {
    try {
      stop(std::chrono::milliseconds(3000));
    } catch (...) {
    }
  }
  if (report_rd_ >= 0) {
    ::close(report_rd_);
  }
  if (stdin_wr_ >= 0) {
    ::close(stdin_wr_);
  }
}

std::optional<std::string> ChildProcess::read_line(std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (eof_) {
      return std::nullopt;
    }
    pollfd p{report_rd_, POLLIN, 0};
    const int r = ::poll(&p, 1, remaining_ms(deadline));
    if (r < 0 && errno == EINTR) {
      continue;
    }
    if (r < 0) {
      fail("poll");
    }
    if (r == 0) {
      return std::nullopt;
    }
    char chunk[4096];
    const ssize_t n = ::read(report_rd_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      eof_ = true;
      continue;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

void ChildProcess::write_line(const std::string& line) {
  if (stdin_wr_ < 0) {
    throw std::logic_error("child has no stdin pipe");
  }
  const std::string text = line + "\n";
  if (::write(stdin_wr_, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
    fail("write to child stdin");
  }
}

std::optional<int> ChildProcess::wait_until(std::chrono::steady_clock::time_point deadline) {
  while (!status_) {
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = st;
      break;
    }
    if (r < 0 && errno != EINTR) {
      fail("waitpid");
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (!status_) {
    ::kill(pid_, SIGTERM);
    if (!wait_until(std::chrono::steady_clock::now() + grace)) {
      ::kill(pid_, SIGKILL);
      wait_until(std::chrono::steady_clock::time_point::max());
    }
  }
  return *status_;
}

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) {
    return "exit " + std::to_string(WEXITSTATUS(status));
  }
  if (WIFSIGNALED(status)) {
    return "signal " + std::to_string(WTERMSIG(status));
  }
  return "status " + std::to_string(status);
}

}  // namespace bolter::bench
