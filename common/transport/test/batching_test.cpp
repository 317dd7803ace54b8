// A batching writer (EndpointOptions::batch) across two processes: on Cyclone what it writes
// reaches a reader in another process only when flushed, while a writer without batching in the
// same participant still sends each sample as written (batching is on for the whole process once
// a batching writer exists: participant.hpp); on Fast DDS every sample goes as written. The
// reader runs in a child process forked before any DDS entity exists, so that the samples cross
// the network (Cyclone delivers to a reader of its own process without it). ctest runs this in a
// private network namespace (bolter_add_dds_test).
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <set>
#include <thread>

#include <bolter/transport/transport.hpp>

namespace {

using namespace std::chrono_literals;
namespace bt = bolter::transport;
using bolter::msg::JointState;

constexpr auto kTimeout = 10s;  // a failure bound, not a speed expectation
// Long enough for a sample written as it is to arrive many times over (a loopback datagram
// takes well under a millisecond); the writer without batching proves it in the same window.
constexpr auto kHeld = 500ms;

bt::QosProfile stream_qos() {
  return bt::qos_profile("control").with_deadline(std::nullopt).with_depth(16);
}

// The child: a reader of bolter/joint_state that writes each sample's joint to `out`, until
// `stop` is closed; then its participant is deleted as usual (a killed Fast DDS process would
// leave its files in /dev/shm).
[[noreturn]] void run_reader(bt::Vendor vendor, int out, int stop) {
  int rc = 1;
  try {
    auto p = bt::Participant::create({.vendor = vendor, .domain = 0, .name = "batch-reader"});
    auto r = p.create_reader<JointState>(
        "bolter/joint_state", {.qos = stream_qos(), .on_sample = [out](const JointState& s) {
                                 // The parent reads until it closes `stop`.
                                 const auto joint = static_cast<char>(s.joint());
                                 (void)!::write(out, &joint, 1);
                               }});
    char c = 0;
    while (::read(stop, &c, 1) > 0) {
    }
    rc = 0;
  } catch (...) {
  }
  ::_exit(rc);
}

// The joints the child reported within `wait`.
std::multiset<int> heard(int in, std::chrono::milliseconds wait) {
  std::multiset<int> got;
  const auto until = std::chrono::steady_clock::now() + wait;
  for (auto now = std::chrono::steady_clock::now(); now < until;
       now = std::chrono::steady_clock::now()) {
    pollfd fd{in, POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - now);
    if (::poll(&fd, 1, static_cast<int>(left.count()) + 1) <= 0) continue;
    char joint = 0;
    if (::read(in, &joint, 1) == 1) got.insert(joint);
  }
  return got;
}

JointState state(int joint) {
  JointState s;
  s.joint(static_cast<std::uint8_t>(joint));
  return s;
}

class Batching : public ::testing::TestWithParam<bt::Vendor> {};

INSTANTIATE_TEST_SUITE_P(Vendors, Batching,
                         ::testing::Values(bt::Vendor::kFast, bt::Vendor::kCyclone),
                         [](const auto& p) { return std::string(bt::to_string(p.param)); });

TEST_P(Batching, ABatchingWritersSamplesLeaveWhenFlushedOtherWritersAsWritten) {
  int fds[2], stop[2];
  ASSERT_EQ(::pipe(fds), 0);
  ASSERT_EQ(::pipe(stop), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(fds[0]);
    ::close(stop[1]);
    run_reader(GetParam(), fds[1], stop[0]);
  }
  ::close(fds[1]);
  ::close(stop[0]);
  const int in = fds[0];
  {
    auto p = bt::Participant::create({.vendor = GetParam(), .domain = 0, .name = "batch-writer"});
    auto batched =
        p.create_writer<JointState>("bolter/joint_state", {.qos = stream_qos(), .batch = true});
    auto plain = p.create_writer<JointState>("bolter/joint_state", {.qos = stream_qos()});
    ASSERT_TRUE(batched.wait_for_matched(1, kTimeout));
    ASSERT_TRUE(plain.wait_for_matched(1, kTimeout));
    // Until the reader has matched both writers (its side may come later): joint 9 from the
    // batching writer, flushed, and joint 8 from the other, again until each was heard.
    bool b = false, q = false;
    for (auto until = std::chrono::steady_clock::now() + kTimeout;
         !(b && q) && std::chrono::steady_clock::now() < until;) {
      if (!b) {
        batched.write(state(9));
        batched.flush();
      }
      if (!q) plain.write(state(8));
      const auto got = heard(in, 50ms);
      b = b || got.contains(9);
      q = q || got.contains(8);
    }
    ASSERT_TRUE(b && q) << "the reader never heard both writers";
    heard(in, 200ms);  // what was still on its way

    for (int j = 1; j <= 3; ++j) batched.write(state(j));
    plain.write(state(7));
    const auto before_flush = heard(in, kHeld);
    EXPECT_EQ(before_flush.count(7), 1u) << "the writer without batching held its sample";
    const std::size_t held = GetParam() == bt::Vendor::kCyclone ? 0u : 1u;
    for (int j = 1; j <= 3; ++j)
      EXPECT_EQ(before_flush.count(j), held) << "joint " << j << " before the flush";
    batched.flush();
    auto after = before_flush;
    for (const int j : heard(in, GetParam() == bt::Vendor::kCyclone ? 2000ms : 200ms))
      after.insert(j);
    for (int j = 1; j <= 3; ++j) EXPECT_EQ(after.count(j), 1u) << "joint " << j << " in all";
  }
  ::close(stop[1]);  // the child deletes its participant and exits
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the reader process failed";
  ::close(in);
}

}  // namespace
