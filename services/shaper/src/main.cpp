// bolter-shaper --params FILE [--joints 1,2,...]
//
// Shapes the planner's setpoints of each joint with that joint's configured shaper (ZVD by
// default, designed on the dominant mode of the joint's configured closed loop, or on an explicit
// mode; pass-through for "none"): the setpoint of tick k+1 in, the reference of tick k+1 out,
// from the data-available callback. Publishes what it runs per joint on bolter/shaper_status
// (transient-local), and a heartbeat.
#include <fmt/format.h>
#include <bolter/log/log.hpp>

#include <array>
#include <atomic>
#include <bolter/app/notify.hpp>
#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <chrono>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "bolter/loop/shaper_channel.hpp"
#include "bolter/services/concurrency.hpp"
#include "bolter/services/joint_setup.hpp"
#include "bolter/services/profile_options.hpp"
#include "bolter/services/rt_options.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bs = bolter::services;
namespace bt = bolter::transport;
namespace msg = bolter::msg;
using namespace std::chrono_literals;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"bolter-shaper: per-joint input shaping of the planned setpoints"};
  bolter::log::Program log_program{"bolter-shaper"};
  bolter::log::add_options(app, log_program);
  bt::ParticipantOptions popts;
  bt::add_transport_options(app, popts);
  bs::RtOptions rt;
  bs::add_rt_options(app, rt);
  std::string params_file;
  std::vector<int> joints = {1, 2, 3, 4, 5, 6};
  int expect_readers = 1;
  app.add_option("--params", params_file, "Per-joint parameter file (deploy/params/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--joints", joints, "Joints to shape (default all six)")
      ->delimiter(',')
      ->check(CLI::Range(1, 6));
  app.add_option("--expect-readers", expect_readers,
                 "bolter/reference (keyed) readers to wait for before READY")
      ->check(CLI::NonNegativeNumber);
  // The shaper writes the per-joint references (layout, hot_qos); command_qos is not its topic
  // but part of the profile it announces.
  bs::ProfileOptions profile_opts(app, {.topics = true, .hot_qos = true});
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  bs::TransportProfile profile;
  try {
    profile = profile_opts.resolve();
  } catch (const bs::ProfileError& e) {
    std::cerr << "bolter-shaper: error: " << e.what() << std::endl;
    return 2;
  }

  bt::ShutdownSignal shutdown;
  bolter::config::Params params;
  std::array<std::optional<bolter::loop::ShaperChannel>, 6> channels;
  std::array<std::optional<bolter::shaping::Shaper>, 6> designs;
  try {
    params = bolter::config::load_params(params_file);
    for (int j : joints) {
      const auto setup = bs::joint_setup(params.joint(j));
      const auto idx = static_cast<size_t>(j - 1);
      designs[idx] = setup.shaper;
      std::optional<bolter::shaping::SampledShaper> sampled;
      if (setup.shaper) sampled.emplace(*setup.shaper, setup.ts_s);
      channels[idx].emplace(std::move(sampled));
      if (setup.shaper) {
        std::string imp;
        for (const auto& i : setup.shaper->impulses)
          imp += fmt::format("{}{:.4f}@{:.4f}s", imp.empty() ? "" : " ", i.amplitude, i.time_s);
        std::cout << fmt::format("shaper: joint {} ({}): {} on w={:.4f} rad/s zeta={:.4f} ({}): {}",
                                 j, setup.name, bolter::shaping::to_string(setup.shaper->type),
                                 setup.shaper->omega_rad_s, setup.shaper->zeta, setup.shaper_source,
                                 imp)
                  << std::endl;
      } else {
        std::cout << fmt::format("shaper: joint {} ({}): {}", j, setup.name, setup.shaper_source)
                  << std::endl;
      }
    }
  } catch (const bolter::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  std::cout << "shaper: " << bs::describe(bs::apply_rt_options(rt)) << std::endl;

  try {
    popts.name = "shaper";
    popts.extra_topics = bs::per_joint_topics();
    const bool per_joint = profile.layout == bs::TopicLayout::kPerJoint;
    auto participant = bt::Participant::create(popts);
    bs::ProfileAnnouncer announcer(participant, "shaper", profile);
    // The keyed topic is written only while someone reads it (see the emulator).
    std::atomic<int> keyed_readers{0};
    auto ref_writer = participant.create_writer<msg::ShapedReference>(
        "bolter/reference", bt::WriterOptions{.on_status = [&](const bt::StatusEvent& e) {
          keyed_readers.store(e.status.matched, std::memory_order_relaxed);
        }});
    keyed_readers.store(ref_writer.status().matched);
    std::array<bt::Writer<msg::ShapedReference>, 6> joint_writers;
    std::vector<bs::MatchRequirement> ready_reqs;
    if (per_joint)
      for (int j : joints) {
        const auto topic = bs::joint_topic("bolter/reference", j);
        joint_writers[static_cast<size_t>(j - 1)] = participant.create_writer<msg::ShapedReference>(
            topic, bt::WriterOptions{.qos = bs::hot_path_qos(profile.hot_qos)});
        ready_reqs.push_back(
            bs::requirement(joint_writers[static_cast<size_t>(j - 1)], 1, topic + " readers"));
      }
    auto status_writer = participant.create_writer<msg::ShaperStatus>("bolter/shaper_status");
    bs::Heartbeat heartbeat(participant, "shaper", 1.0);

    // What it runs, per joint (transient-local: a late console still sees it).
    for (int j : joints) {
      const auto idx = static_cast<size_t>(j - 1);
      msg::ShaperStatus s;
      s.joint(static_cast<std::uint8_t>(j));
      s.header().seq(static_cast<std::uint64_t>(j));
      s.header().stamp_ns(bs::realtime_ns());
      if (designs[idx]) {
        s.shaper_type(std::string(bolter::shaping::to_string(designs[idx]->type)));
        s.omega_rad_s(designs[idx]->omega_rad_s);
        s.zeta(designs[idx]->zeta);
        for (const auto& i : designs[idx]->impulses) {
          s.amplitudes().push_back(i.amplitude);
          s.times_s().push_back(i.time_s);
        }
      } else {
        s.shaper_type("none");
      }
      status_writer.write(s);
    }

    bs::SpinFlag lock;  // samples of different joints may arrive on different threads
    std::uint64_t seq = 0;
    msg::ShapedReference out;
    auto reader = participant.create_reader<msg::JointSetpoint>(
        "bolter/setpoint",
        // A reader without a deadline matches the planner's (3 ms) writer and skips the
        // per-sample deadline bookkeeping (see service_runtime.hpp, hot_path_qos).
        bt::ReaderOptions<msg::JointSetpoint>{
            .qos = bs::hot_path_qos("no-deadline"), .on_sample = [&](const msg::JointSetpoint& sp) {
              const int j = sp.joint();
              if (j < 1 || j > 6 || !channels[static_cast<size_t>(j - 1)]) return;
              lock.lock();
              auto& ch = *channels[static_cast<size_t>(j - 1)];
              const auto r = ch.on_setpoint(sp.header().tick(), sp.position());
              if (r) {
                out.joint(sp.joint());
                out.header().seq(++seq);
                out.header().tick(r->tick);
                out.header().stamp_ns(sp.header().stamp_ns());
                out.setpoint_seq(sp.header().seq());
                out.position(r->position);
                out.unshaped_position(r->unshaped);
                out.shaping_active(ch.active());
                if (keyed_readers.load(std::memory_order_relaxed) > 0) ref_writer.write(out);
                if (auto& w = joint_writers[static_cast<size_t>(j - 1)]) w.write(out);
              }
              lock.unlock();
            }});

    ready_reqs.push_back(bs::requirement(reader, 1, "bolter/setpoint writers"));
    ready_reqs.push_back(bs::requirement(ref_writer, expect_readers, "bolter/reference readers"));
    if (!bs::wait_until_ready("shaper", ready_reqs, shutdown)) return 0;
    while (!shutdown.wait_for(1s)) {
      bolter::app::watchdog().kick();
      heartbeat.beat(msg::HEALTH_OK, "");
    }
    lock.lock();
    std::string summary;
    for (int j : joints) {
      const auto& c = channels[static_cast<size_t>(j - 1)]->counters();
      summary += fmt::format(" j{}: {} shaped, {} repeated, {} stale, {} gap", j, c.shaped,
                             c.repeated, c.stale, c.gap_ticks);
    }
    lock.unlock();
    std::cout << "SUMMARY shaper: stopped;" << summary << std::endl;
  } catch (const bt::Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
