#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bolter/transport/transport.hpp>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/recorder/sample_codec.hpp"
#include "bolter/services/service_runtime.hpp"
#include "cli_support.hpp"

namespace bolter::bag::cli {

namespace br = bolter::recorder;
namespace bt = bolter::transport;
namespace bs = bolter::services;
namespace bb = bolter::bag;
using namespace std::chrono_literals;

namespace {

constexpr auto kResendPeriod = 100ms;  // re-send an unanswered tick

template <class T>
std::map<std::uint64_t, T> per_tick(const br::Recording& bag, const std::string& topic, int joint) {
  std::map<std::uint64_t, T> out;
  const auto* t = bag.find_topic(topic);
  if (!t)
    throw br::BagError(bag.file().string() + ": no " + topic +
                       " recorded (a one-component replay of a controller needs its inputs)");
  br::SampleFilter f;
  f.topic_ids = {t->id};
  bag.for_each_sample(f, [&](const br::SampleView& v) {
    T s;
    if (!br::decode(v.data, s)) throw br::BagError(bag.file().string() + ": malformed " + topic);
    if (s.joint() == joint) out.try_emplace(s.header().tick(), s);
    return true;
  });
  return out;
}

}  // namespace

// ---------------------------------------------------------------- one component
// Feeds one joint controller process, in lockstep, the recorded inputs of its joint (the shaped
// reference and the joint state of every tick, tick 0 without a reference as in the system) and
// compares the valve command it answers for each tick with the recorded one.
int check_component(const br::Recording& bag, const ComponentOptions& o) {
  const auto meta = bag.metadata();
  if (!meta.count("mode") || meta.at("mode") != "lockstep")
    throw br::BagError(bag.file().string() + ": a one-component replay needs a lockstep recording");
  const auto states = per_tick<bolter::msg::JointState>(bag, "bolter/joint_state", o.joint);
  const auto refs = per_tick<bolter::msg::ShapedReference>(bag, "bolter/reference", o.joint);
  if (states.empty())
    throw br::BagError(fmt::format("no joint state of joint {} recorded", o.joint));
  const auto changes = bb::recorded_changes(bag, o.joint);
  const fs::path work = o.work_dir.empty() ? fs::temp_directory_path() /
                                                 fmt::format("bolter-bag-component-{}", ::getpid())
                                           : fs::path(o.work_dir);
  const std::string recorded_params =
      o.params.empty() ? bb::checked_recorded_params(bag) : std::string();
  fs::create_directories(work);
  struct RemoveTemporary {  // on every way out; a given --work-dir is kept
    fs::path dir;
    ~RemoveTemporary() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  } cleanup{o.work_dir.empty() ? work : fs::path()};
  fs::path params = o.params;
  if (params.empty()) {
    params = work / "params.yaml";
    std::ofstream(params) << recorded_params;
  }
  // The controller under test, reliable on both sides so that no input or output is lost.
  const std::string controller =
      o.controller.empty() ? sibling_binary("services/joint_controller/bolter-joint-controller",
                                            "bolter-joint-controller")
                           : o.controller;
  const auto log = work / "controller.log";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const std::string j = std::to_string(o.joint), p = params.string();
    ::execl(controller.c_str(), controller.c_str(), "--joint", j.c_str(), "--mode", "lockstep",
            "--params", p.c_str(), "--hot-qos", "reliable", "--command-qos", "reliable", nullptr);
    ::_exit(127);
  }
  struct Reap {
    pid_t pid;
    ~Reap() {
      ::kill(pid, SIGTERM);
      ::waitpid(pid, nullptr, 0);
    }
  } reap{pid};
  bt::ParticipantOptions popts;
  popts.name = "bolter-bag-component";
  popts.extra_topics = bs::service_topics();
  auto participant = bt::Participant::create(popts);
  const auto qos = bs::hot_path_qos("reliable");
  auto state_writer = participant.create_writer<bolter::msg::JointState>(
      bs::joint_topic("bolter/joint_state", o.joint), {.qos = qos});
  auto ref_writer = participant.create_writer<bolter::msg::ShapedReference>(
      bs::joint_topic("bolter/reference", o.joint), {.qos = qos});
  std::mutex m;
  std::condition_variable cv;
  std::map<std::uint64_t, bolter::msg::ValveCommand> answers;
  auto command_reader = participant.create_reader<bolter::msg::ValveCommand>(
      "bolter/valve_command", bt::ReaderOptions<bolter::msg::ValveCommand>{
                                  .qos = qos, .on_sample = [&](const bolter::msg::ValveCommand& c) {
                                    if (c.joint() != o.joint) return;
                                    std::lock_guard lock(m);
                                    answers.try_emplace(c.state_tick(), c);
                                    cv.notify_all();
                                  }});
  // Parameter changes: the recorded requests, and the replayed controller's answers.
  auto change_writer =
      participant.create_writer<bolter::msg::ParameterChange>("bolter/parameter_change");
  std::map<std::uint64_t, bolter::msg::ControllerStatus> change_answers;  // by change_id
  auto status_reader = participant.create_reader<bolter::msg::ControllerStatus>(
      "bolter/controller_status", bt::ReaderOptions<bolter::msg::ControllerStatus>{
                                      .on_sample = [&](const bolter::msg::ControllerStatus& s) {
                                        if (s.joint() != o.joint || s.change_id() == 0) return;
                                        std::lock_guard lock(m);
                                        change_answers[s.change_id()] = s;
                                        cv.notify_all();
                                      }});
  const auto ready_until = std::chrono::steady_clock::now() + 20s;
  while (slurp(log).find("READY") == std::string::npos) {
    if (std::chrono::steady_clock::now() > ready_until || ::waitpid(pid, nullptr, WNOHANG) == pid)
      throw br::BagError("the controller did not get ready: " + slurp(log));
    std::this_thread::sleep_for(10ms);
  }
  // Our side of the matches too: a volatile sample written before its reader is matched is lost.
  if (!state_writer.wait_for_matched(1, 10s) || !ref_writer.wait_for_matched(1, 10s) ||
      !command_reader.wait_for_matched(1, 10s) ||
      (!changes.empty() &&
       (!change_writer.wait_for_matched(1, 10s) || !status_reader.wait_for_matched(1, 10s))))
    throw br::BagError("the controller's endpoints did not match: " + slurp(log));
  const auto show = progress_printer("replayed ticks", o.progress);
  br::BagWriter out(work / "component.bag", true);
  out.set_metadata("mode", "lockstep");
  const auto topic = out.add_topic("bolter/valve_command", "bolter::msg::ValveCommand", "", "");
  out.begin();
  const auto writer = out.add_writer(topic, "component");
  std::vector<std::vector<std::byte>> keep;
  std::uint64_t n = 0;
  for (const auto& [tick, state] : states) {
    if (const auto c = changes.find(tick); c != changes.end()) {
      // Fed before the inputs of the tick it took effect at; the controller stages it (its
      // CHANGE_PENDING answer) and adopts it at that tick boundary.
      change_writer.write(c->second);
      const auto id = c->second.request_id();
      std::unique_lock lock(m);
      if (!cv.wait_for(lock, std::chrono::milliseconds(o.tick_timeout_ms),
                       [&] { return change_answers.count(id) > 0; }))
        throw br::BagError(
            fmt::format("the controller did not answer parameter change {} within "
                        "{} ms",
                        id, o.tick_timeout_ms));
      if (change_answers.at(id).change_result() == bolter::msg::CHANGE_REFUSED) {
        std::cout << fmt::format(
            "DIVERGED: parameter change {} took effect at tick {} in the recording; the replayed "
            "controller refused it: {}\n",
            id, tick, change_answers.at(id).change_reason().to_string());
        return kExitDiverged;
      }
    }
    // Re-sent like the plant emulator does (a controller answers a repeated state with the same
    // command, without a second update).
    const auto give_up =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(o.tick_timeout_ms);
    std::unique_lock lock(m);
    for (;;) {
      lock.unlock();
      if (const auto r = refs.find(tick); r != refs.end()) ref_writer.write(r->second);
      state_writer.write(state);
      lock.lock();
      if (cv.wait_for(lock, kResendPeriod, [&, t = tick] { return answers.count(t) > 0; })) break;
      if (std::chrono::steady_clock::now() > give_up)
        throw br::BagError(fmt::format("the controller did not answer tick {} within {} ms", tick,
                                       o.tick_timeout_ms));
    }
    const auto& c = answers.at(tick);
    keep.push_back(br::encode(c));
    out.add_sample({topic, writer, 0, 0, c.header().seq(), c.header().tick(), keep.back()});
    if (show) show(++n, states.size());
  }
  out.commit();
  out.finish();
  bb::CompareOptions copt;
  copt.topics = {"bolter/valve_command"};
  copt.key = std::to_string(o.joint);
  copt.tolerance = o.tolerance;
  const br::BagReader actual(work / "component.bag");
  const auto result = bb::compare(bag, actual, copt);
  std::cout << fmt::format(
                   "joint_controller.{} fed {} recorded ticks of its inputs and {} "
                   "parameter change(s)\n",
                   o.joint, states.size(), changes.size())
            << bb::format_compare(result, copt);
  return result.equal() ? 0 : kExitDiverged;
}

}  // namespace bolter::bag::cli
