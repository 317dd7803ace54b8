#include "bolter/launcher/supervisor.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace bl = bolter::launcher;
using namespace std::chrono_literals;

namespace {

bl::ChildSpec shell(const std::string& name, const std::string& script, bool wait_ready = true) {
  bl::ChildSpec s;
  s.name = name;
  s.binary = "/bin/sh";
  s.args = {"-c", script};
  s.wait_ready = wait_ready;
  return s;
}

// Polls until pred() or the (generous, not asserted) limit passes.
template <class Pred>
void pump(bl::Supervisor& sup, Pred pred, std::vector<bl::ChildEvent>* all = nullptr) {
  for (int i = 0; i < 500 && !pred(); ++i) {
    auto ev = sup.poll(20ms);
    if (all) all->insert(all->end(), ev.begin(), ev.end());
  }
}

bool alive(pid_t pid) { return ::kill(pid, 0) == 0; }

// Any live (non-zombie) process in the group?
bool group_has_live_member(pid_t pgid) {
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const auto name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    std::getline(in, stat);
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    long ppid = 0, pgrp = 0;
    rest >> state >> ppid >> pgrp;
    if (pgrp == pgid && state != 'Z') return true;
  }
  return false;
}

}  // namespace

TEST(Supervisor, ReadyLinesOutputAndExitCodesAreReported) {
  std::map<std::string, std::vector<std::string>> lines;
  bl::Supervisor sup([&](const std::string& n, std::string_view l) { lines[n].emplace_back(l); });
  sup.start(shell("a", "echo hello; echo READY a; sleep 0.1; exit 3"));
  sup.start(shell("b", "echo READY; exec sleep 30"));
  std::vector<bl::ChildEvent> events;
  pump(
      sup, [&] { return sup.all_ready() && !sup.running(0); }, &events);
  EXPECT_TRUE(sup.all_ready());
  EXPECT_EQ(lines["a"], (std::vector<std::string>{"hello", "READY a"}));
  ASSERT_TRUE(sup.exit_code(0).has_value());
  EXPECT_EQ(*sup.exit_code(0), 3);
  EXPECT_TRUE(sup.running(1));
  const pid_t b = sup.pid(1);
  EXPECT_TRUE(sup.stop(2s).empty());  // sleep dies on SIGTERM
  EXPECT_FALSE(alive(b));
}

TEST(Supervisor, ChildrenIgnoringSigtermAreKilledAfterTheTimeout) {
  bl::Supervisor sup(nullptr);
  // The shell ignores TERM and so does its sleep child (same group): both must go.
  sup.start(shell("stubborn", "trap '' TERM; echo READY; sleep 30 & wait; sleep 30"));
  pump(sup, [&] { return sup.all_ready(); });
  const pid_t p = sup.pid(0);
  const auto killed = sup.stop(300ms);
  ASSERT_EQ(killed.size(), 1u);
  EXPECT_EQ(killed[0], "stubborn");
  EXPECT_FALSE(alive(p));
  EXPECT_FALSE(group_has_live_member(p));  // nothing left in its process group
}

TEST(Supervisor, CrashIsReportedAndOnFailureRestartsUpToTheLimit) {
  bl::Supervisor sup(nullptr);
  auto spec = shell("crasher", "kill -SEGV $$");
  spec.restart = bl::RestartPolicy::kOnFailure;
  spec.max_restarts = 2;
  sup.start(spec);
  std::vector<bl::ChildEvent> events;
  pump(
      sup, [&] { return !sup.running(0); }, &events);
  int exits = 0, restarts = 0, exits_restarting = 0;
  for (const auto& e : events) {
    if (e.kind == bl::ChildEvent::Kind::kExited) {
      ++exits;
      EXPECT_TRUE(e.signaled);
      EXPECT_EQ(e.signal, SIGSEGV);
      if (e.restarting) ++exits_restarting;
    }
    if (e.kind == bl::ChildEvent::Kind::kRestarted) ++restarts;
  }
  EXPECT_EQ(restarts, 2);
  EXPECT_EQ(exits, 3);             // first run + two restarts
  EXPECT_EQ(exits_restarting, 2);  // the third exit is past max_restarts: not restarted
  EXPECT_EQ(bl::describe_exit(139, true, SIGSEGV), "killed by SIGSEGV");
}

TEST(Supervisor, ExecFailureThrowsNamingTheChild) {
  bl::Supervisor sup(nullptr);
  bl::ChildSpec s;
  s.name = "ghost";
  s.binary = "/nonexistent/bolter-ghost";
  try {
    sup.start(s);
    ADD_FAILURE() << "exec of a missing binary must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ghost"), std::string::npos);
  }
}

// The CPU a running child has used so far (from /proc) agrees with the child's own account
// (the shell's `times`: user and system time of the shell itself), and after it exits the
// figure from wait4() is at least as large.
TEST(Supervisor, CpuOfARunningChildAgreesWithItsOwnAccount) {
  std::vector<std::string> lines;
  bl::Supervisor sup([&](const std::string&, std::string_view l) { lines.emplace_back(l); });
  // Some CPU work first (a few tenths of a second of shell arithmetic), then idle.
  sup.start(shell("busy",
                  "i=0; while [ $i -lt 300000 ]; do i=$((i+1)); done; times; echo READY; "
                  "exec sleep 30"));
  pump(sup, [&] { return sup.all_ready(); });
  ASSERT_TRUE(sup.all_ready());
  const double so_far = sup.cpu_seconds_so_far(0);
  // `times` prints "XmU.UUUs XmS.SSSs" (the shell), then the same for its children.
  ASSERT_FALSE(lines.empty());
  double um = 0, us = 0, sm = 0, ss = 0;
  ASSERT_EQ(std::sscanf(lines[0].c_str(), "%lfm%lfs %lfm%lfs", &um, &us, &sm, &ss), 4) << lines[0];
  const double own = 60 * um + us + 60 * sm + ss;
  // /proc counts in clock ticks (10 ms) and also holds the shell's start-up and the exec.
  constexpr double kTickS = 0.01;
  EXPECT_GE(so_far, own - 2 * kTickS);
  EXPECT_LE(so_far, own + 5 * kTickS);
  EXPECT_GT(own, 0.0);
  sup.stop(2s);
  EXPECT_GE(sup.cpu_seconds(0), so_far - 2 * kTickS);             // the exact figure after the exit
  EXPECT_FALSE(bl::process_cpu_seconds(0x7fffffff).has_value());  // no such process
}
