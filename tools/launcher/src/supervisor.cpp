#include "bolter/launcher/supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include <fmt/format.h>

namespace bolter::launcher {

std::string describe_exit(int exit_code, bool signaled, int signal) {
  if (signaled) {
    const char* n = sigabbrev_np(signal);
    return fmt::format("killed by SIG{}", n ? n : std::to_string(signal).c_str());
  }
  return fmt::format("exit {}", exit_code);
}

Supervisor::Supervisor(LineSink sink) : sink_(std::move(sink)) {
  // Orphaned grandchildren are re-parented to us (not to init), so poll() can reap them and
  // nothing is left behind as a zombie or a stray process.
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
}

Supervisor::~Supervisor() {
  if (any_running()) stop(std::chrono::milliseconds(2000));
  for (auto& c : children_)
    if (c.out_fd >= 0) ::close(c.out_fd);
}

size_t Supervisor::start(ChildSpec spec) {
  Child c;
  c.spec = std::move(spec);
  spawn(c);
  children_.push_back(std::move(c));
  return children_.size() - 1;
}

void Supervisor::spawn(Child& c) {
  int out[2];
  int err_pipe[2];  // CLOEXEC: closed by a successful exec, carries errno if exec fails
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error(fmt::format("{}: pipe: {}", c.spec.name, std::strerror(errno)));

  // Build argv/envp before fork: the child must not allocate.
  std::vector<std::string> argv_s;
  argv_s.push_back(c.spec.binary.string());
  argv_s.insert(argv_s.end(), c.spec.args.begin(), c.spec.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e) {
    std::string_view kv(*e);
    bool overridden = false;
    for (const auto& [k, v] : c.spec.env)
      if (kv.substr(0, kv.find('=')) == k) overridden = true;
    if (!overridden) env_s.emplace_back(kv);
  }
  for (const auto& [k, v] : c.spec.env) env_s.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error(fmt::format("{}: fork: {}", c.spec.name, std::strerror(errno)));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // launcher already gone
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(out[1], STDERR_FILENO);
    ::close(out[0]);
    ::close(err_pipe[0]);
    // Restore default signal dispositions the launcher changed.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execve(argv[0], argv.data(), envp.data());
    const int e = errno;
    [[maybe_unused]] auto n = ::write(err_pipe[1], &e, sizeof e);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so the group exists before any kill
  ::close(out[1]);
  ::close(err_pipe[1]);
  int child_errno = 0;
  const auto n = ::read(err_pipe[0], &child_errno, sizeof child_errno);
  ::close(err_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    ::waitpid(pid, nullptr, 0);
    ::close(out[0]);
    throw std::runtime_error(fmt::format("{}: cannot execute '{}': {}", c.spec.name,
                                         c.spec.binary.string(), std::strerror(child_errno)));
  }
  ::fcntl(out[0], F_SETFL, ::fcntl(out[0], F_GETFL) | O_NONBLOCK);
  if (c.out_fd >= 0) ::close(c.out_fd);
  c.out_fd = out[0];
  c.pid = pid;
  c.partial.clear();
  c.started_at = Clock::now();
  c.ready_at.reset();
  c.exit_code.reset();
  all_pids_.push_back(pid);
}

void Supervisor::handle_line(Child& c, std::string_view line, std::vector<ChildEvent>& events,
                             size_t index) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (!c.ready_at && line.substr(0, 5) == "READY") {
    c.ready_at = Clock::now();
    events.push_back({ChildEvent::Kind::kReady, index, c.pid});
  }
  if (sink_) sink_(c.spec.name, line);
}

void Supervisor::drain(Child& c, bool to_eof, std::vector<ChildEvent>& events, size_t index) {
  if (c.out_fd < 0) return;
  char buf[4096];
  for (;;) {
    const auto n = ::read(c.out_fd, buf, sizeof buf);
    if (n > 0) {
      c.partial.append(buf, static_cast<size_t>(n));
      size_t start = 0;
      for (auto nl = c.partial.find('\n'); nl != std::string::npos;
           nl = c.partial.find('\n', start)) {
        handle_line(c, std::string_view(c.partial).substr(start, nl - start), events, index);
        start = nl + 1;
      }
      c.partial.erase(0, start);
      continue;
    }
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {  // EOF: all writers closed
      if (!c.partial.empty()) handle_line(c, c.partial, events, index);
      c.partial.clear();
      ::close(c.out_fd);
      c.out_fd = -1;
      return;
    }
    if (n < 0 && errno == EINTR) continue;
    if (!to_eof) return;
    // A dead child's helpers may still hold the pipe; do not block on them.
    return;
  }
}

std::optional<double> process_cpu_seconds(pid_t pid) {
  // Fields 14 and 15 (utime, stime in clock ticks), counted after the ")" that ends the
  // command name (which may itself hold spaces).
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::stringstream whole;
  whole << in.rdbuf();
  const std::string text = whole.str();
  const auto close = text.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(text.substr(close + 1));
  std::string skip;
  for (int f = 3; f <= 13; ++f) fields >> skip;
  double utime = 0, stime = 0;
  if (!(fields >> utime >> stime)) return std::nullopt;
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double Supervisor::cpu_seconds_so_far(size_t i) const {
  const auto& c = children_[i];
  return c.cpu_s + (c.pid > 0 ? process_cpu_seconds(c.pid).value_or(0.0) : 0.0);
}

std::vector<ChildEvent> Supervisor::poll(std::chrono::milliseconds timeout) {
  std::vector<ChildEvent> events;
  std::vector<pollfd> fds;
  std::vector<size_t> owners;
  for (size_t i = 0; i < children_.size(); ++i) {
    if (children_[i].out_fd >= 0) {
      fds.push_back({children_[i].out_fd, POLLIN, 0});
      owners.push_back(i);
    }
  }
  if (fds.empty()) {
    std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(20)));
  } else {
    ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
    for (size_t k = 0; k < fds.size(); ++k)
      if (fds[k].revents != 0) drain(children_[owners[k]], false, events, owners[k]);
  }
  for (;;) {
    int status = 0;
    rusage ru{};
    const pid_t r = ::wait4(-1, &status, WNOHANG, &ru);
    if (r <= 0) break;
    size_t i = 0;
    while (i < children_.size() && children_[i].pid != r) ++i;
    if (i == children_.size()) continue;  // a reaped grandchild
    auto& c = children_[i];
    c.cpu_s += static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
               1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    drain(c, true, events, i);
    ChildEvent ev{ChildEvent::Kind::kExited, i, r};
    ev.signaled = WIFSIGNALED(status);
    ev.signal = ev.signaled ? WTERMSIG(status) : 0;
    ev.exit_code = ev.signaled ? 128 + ev.signal : WEXITSTATUS(status);
    ::kill(-c.pid, SIGKILL);  // leftovers of its group, if any
    c.exit_code = ev.exit_code;
    c.pid = -1;
    const bool failed = ev.exit_code != 0;
    const bool again = c.spec.restart == RestartPolicy::kAlways ||
                       (c.spec.restart == RestartPolicy::kOnFailure && failed);
    ev.restarting = again && c.restarts < c.spec.max_restarts;
    events.push_back(ev);
    if (ev.restarting) {
      ++c.restarts;
      spawn(c);
      events.push_back({ChildEvent::Kind::kRestarted, i, c.pid});
    }
  }
  return events;
}

bool Supervisor::all_ready() const {
  for (const auto& c : children_)
    if (c.spec.wait_ready && !c.ready_at) return false;
  return true;
}

bool Supervisor::any_running() const {
  for (const auto& c : children_)
    if (c.pid > 0) return true;
  return false;
}

std::vector<std::string> Supervisor::stop(std::chrono::milliseconds timeout) {
  std::vector<pid_t> groups;  // each child leads its own process group
  for (auto& c : children_) c.spec.restart = RestartPolicy::kNever;
  for (auto& c : children_)
    if (c.pid > 0) {
      groups.push_back(c.pid);
      ::kill(-c.pid, SIGTERM);
    }
  const auto deadline = Clock::now() + timeout;
  while (any_running() && Clock::now() < deadline) poll(std::chrono::milliseconds(20));
  std::vector<std::string> killed;
  for (auto& c : children_) {
    if (c.pid <= 0) continue;
    killed.push_back(c.spec.name);
    ::kill(-c.pid, SIGKILL);
  }
  while (any_running()) poll(std::chrono::milliseconds(20));
  // A group's other members (a shell's background job) got the same signals but die on their
  // own time; once the leader is gone they are ours to reap (we are their subreaper). Wait for
  // each group to be empty, so that nothing a child started outlives stop(). Bounded: a member
  // in uninterruptible sleep is left to init rather than hanging the launcher.
  const auto reap_deadline = Clock::now() + std::chrono::seconds(2);
  for (const pid_t g : groups) {
    while (Clock::now() < reap_deadline) {
      const pid_t r = ::waitpid(-g, nullptr, WNOHANG);
      if (r < 0) break;  // ECHILD: no member of g is left
      if (r == 0) {
        ::kill(-g, SIGKILL);  // a member forked after the group was killed
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
  }
  return killed;
}

}  // namespace bolter::launcher
