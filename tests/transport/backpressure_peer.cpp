// The back-pressure case of transport-test.sh, two modes of bolter-transport-peer:
//
//   backpressure-sink    a reliable keep-all JointState reader; exits 0 once it holds every
//                        sample the writer announced (seq 1..N, each once), 1 if that takes
//                        longer than the timeout
//   backpressure-writer  a reliable keep-all JointState writer. Once matched it creates its
//                        ready file; the script then stops the sink (SIGSTOP) and creates the
//                        wait file. The writer writes until the transport throws WriteTimeout
//                        (the history is full of samples the stopped sink never acknowledged),
//                        creates the blocked file (the script resumes the sink), writes the
//                        refused sample again until accepted, and announces N in the count file.
// So the case shows that a blocked keep-all write is reported as WriteTimeout, that the refused
// sample was not written (the sink would see a duplicate or a gap otherwise), and that writing
// it again is the remedy.
#include <fmt/core.h>
#include <bolter/transport/transport.hpp>

#include "backpressure.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace bolter::transport::testing {
namespace {

using namespace std::chrono_literals;
namespace bt = bolter::transport;
using bolter::msg::JointState;

constexpr auto kTimeout = 30s;
// A stopped reader acknowledges nothing, so the writer must block within its history's limit
// (Fast DDS: 1000 samples per instance; Cyclone: the writer-history watermark, some hundred kB).
constexpr std::uint64_t kMaxUnblocked = 200000;

bt::QosProfile keep_all() {
  bt::QosProfile q = bt::qos_profile("status");
  q.name = "backpressure";
  q.history = bt::History::kKeepAll;
  return q;
}

bool wait_for_file(const std::string& path) {
  const auto end = std::chrono::steady_clock::now() + kTimeout;
  while (!std::filesystem::exists(path)) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

JointState sample(std::uint64_t seq) {
  JointState s;
  s.header().seq(seq);
  s.joint(1);
  s.position(1e-6 * static_cast<double>(seq));
  return s;
}

}  // namespace

int backpressure_writer(const ParticipantOptions& dds, const std::string& ready,
                        const std::string& wait, const std::string& blocked,
                        const std::string& count_file) {
  auto p = bt::Participant::create(dds);
  auto w = p.create_writer<JointState>("bolter/joint_state", {.qos = keep_all()});
  if (!w.wait_for_matched(1, kTimeout)) return fmt::print(stderr, "writer: no sink\n"), 1;
  std::ofstream(ready) << "matched\n";
  if (!wait_for_file(wait)) return fmt::print(stderr, "writer: sink never stopped\n"), 1;
  std::uint64_t seq = 1;
  std::string reason;
  for (; seq <= kMaxUnblocked; ++seq) {
    try {
      w.write(sample(seq));
    } catch (const bt::WriteTimeout& e) {
      reason = e.what();
      break;
    }
  }
  if (reason.empty())
    return fmt::print(stderr, "writer: {} writes to a stopped sink never blocked\n", seq - 1), 1;
  fmt::print("writer[{}]: write {} refused: {}\n", bt::to_string(p.vendor()), seq, reason);
  std::ofstream(blocked) << "blocked\n";
  for (const auto end = std::chrono::steady_clock::now() + kTimeout;;) {
    try {
      w.write(sample(seq));
      break;
    } catch (const bt::WriteTimeout&) {
      if (std::chrono::steady_clock::now() > end)
        return fmt::print(stderr, "writer: sample {} still refused after the sink resumed\n", seq),
               1;
    }
  }
  if (!w.wait_for_acks(kTimeout)) return fmt::print(stderr, "writer: not acknowledged\n"), 1;
  // Written under another name and renamed: the sink waits for the file to exist and must
  // never read it half written (an empty file reads as N = 0).
  std::ofstream(count_file + ".part") << seq << "\n";
  std::filesystem::rename(count_file + ".part", count_file);
  fmt::print("writer: {} samples written, the refused one again after the sink resumed\n", seq);
  return 0;
}

int backpressure_sink(const ParticipantOptions& dds, const std::string& ready,
                      const std::string& count_file) {
  auto p = bt::Participant::create(dds);
  std::mutex mutex;
  std::multiset<std::uint64_t> seen;
  auto r = p.create_reader<JointState>("bolter/joint_state",
                                       {.qos = keep_all(), .on_sample = [&](const JointState& s) {
                                          std::lock_guard lock(mutex);
                                          seen.insert(s.header().seq());
                                        }});
  if (!r.wait_for_matched(1, kTimeout)) return fmt::print(stderr, "sink: no writer\n"), 1;
  std::ofstream(ready) << "matched\n";
  if (!wait_for_file(count_file)) return fmt::print(stderr, "sink: writer never finished\n"), 1;
  std::uint64_t n = 0;
  std::ifstream(count_file) >> n;
  const auto end = std::chrono::steady_clock::now() + kTimeout;
  for (;; std::this_thread::sleep_for(5ms)) {
    std::lock_guard lock(mutex);
    if (seen.size() >= n || std::chrono::steady_clock::now() > end) break;
  }
  std::lock_guard lock(mutex);
  // Exactly seq 1..n, each once: the multiset's size, its ends and no repeat say so.
  const bool exact = seen.size() == n && n > 0 && *seen.begin() == 1 && *seen.rbegin() == n &&
                     std::set<std::uint64_t>(seen.begin(), seen.end()).size() == n;
  fmt::print("sink[{}]: {} samples of {} announced, {}\n", bt::to_string(p.vendor()), seen.size(),
             n, exact ? "each once" : "NOT each once");
  return exact ? 0 : 1;
}

}  // namespace bolter::transport::testing
