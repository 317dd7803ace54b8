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
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "bolter/loop/shaper_channel.hpp"
#include "bolter/services/change_book.hpp"
#include "bolter/services/concurrency.hpp"
#include "bolter/services/joint_setup.hpp"
#include "bolter/services/parameter_change.hpp"
#include "bolter/services/profile_options.hpp"
#include "bolter/services/rt_options.hpp"
#include "bolter/services/service_runtime.hpp"

namespace bs = bolter::services;
namespace bt = bolter::transport;
namespace msg = bolter::msg;
using namespace std::chrono_literals;

namespace {

// The design part of a ShaperStatus (type, mode, impulses).
void describe(msg::ShaperStatus& s, const std::optional<bolter::shaping::Shaper>& design) {
  s.amplitudes().clear();
  s.times_s().clear();
  s.omega_rad_s(0.0);
  s.zeta(0.0);
  if (!design) {
    s.shaper_type("none");
    return;
  }
  s.shaper_type(std::string(bolter::shaping::to_string(design->type)));
  s.omega_rad_s(design->omega_rad_s);
  s.zeta(design->zeta);
  for (const auto& i : design->impulses) {
    s.amplitudes().push_back(i.amplitude);
    s.times_s().push_back(i.time_s);
  }
}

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
  std::array<bs::JointSetup, 6> setups;  // the models a shaper change is designed on
  std::uint64_t view_period = 0;         // bolter/reference/view
  try {
    params = bolter::config::load_params(params_file);
    view_period = bs::view_period_ticks(profile, params.sample_time_s());
    for (int j : joints) {
      const auto setup = bs::joint_setup(params.joint(j));
      const auto idx = static_cast<size_t>(j - 1);
      setups[idx] = setup;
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
    popts.extra_topics = bs::service_topics();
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
    bs::ViewWriter<msg::ShapedReference> ref_view(participant, "bolter/reference", view_period,
                                                  static_cast<int>(joints.size()));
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
    std::array<msg::ShaperStatus, 6> statuses;
    std::uint64_t status_seq = 0;
    const auto publish = [&](int j) {
      auto& s = statuses[static_cast<size_t>(j - 1)];
      s.joint(static_cast<std::uint8_t>(j));
      s.header().seq(++status_seq);
      s.header().stamp_ns(bs::realtime_ns());
      status_writer.write(s);
    };
    for (int j : joints) {
      describe(statuses[static_cast<size_t>(j - 1)], designs[static_cast<size_t>(j - 1)]);
      publish(j);
    }
    auto change_reader = participant.create_reader<msg::ParameterChange>("bolter/parameter_change");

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
              const auto r = ch.on_setpoint(sp.header().tick(), sp.position(), sp.velocity(),
                                            sp.acceleration());
              if (r) {
                out.joint(sp.joint());
                out.header().seq(++seq);
                out.header().tick(r->tick);
                out.header().stamp_ns(sp.header().stamp_ns());
                out.setpoint_seq(sp.header().seq());
                out.position(r->position);
                out.velocity(r->velocity);
                out.acceleration(r->acceleration);
                out.unshaped_position(r->unshaped);
                out.shaping_active(ch.active());
                if (keyed_readers.load(std::memory_order_relaxed) > 0) ref_writer.write(out);
                ref_view.write(out);
                if (auto& w = joint_writers[static_cast<size_t>(j - 1)]) w.write(out);
              }
              lock.unlock();
            }});

    ready_reqs.push_back(bs::requirement(reader, 1, "bolter/setpoint writers"));
    ready_reqs.push_back(bs::requirement(ref_writer, expect_readers, "bolter/reference readers"));
    if (!bs::wait_until_ready("shaper", ready_reqs, shutdown)) return 0;
    // Main thread: shaper changes (polled every 10 ms: designed here, handed to the channel
    // under the spin flag, taken over at a tick boundary), the heartbeat once a second.
    std::array<bs::ChangeBook, 6> books;  // which request each answer is for, per joint
    std::array<std::uint64_t, 6> switches_seen{};
    std::array<std::optional<bolter::shaping::Shaper>, 6> staged_design;
    auto next_beat = std::chrono::steady_clock::now();
    const auto answer = [&](int j, std::uint64_t id, msg::ChangeResult r, std::uint64_t tick,
                            const std::string& reason) {
      auto& s = statuses[static_cast<size_t>(j - 1)];
      s.change_id(id);
      s.change_result(r);
      s.change_tick(tick);
      s.change_reason(reason.substr(0, 255));
      publish(j);
    };
    // CHANGE_ACCEPTED for the staged change joint j's channel took over since last seen.
    const auto report_switch = [&](int j) {
      const auto idx = static_cast<size_t>(j - 1);
      lock.lock();
      const auto switches = channels[idx]->switches();
      const auto at = channels[idx]->switched_at();
      lock.unlock();
      if (switches == switches_seen[idx]) return;
      switches_seen[idx] = switches;
      if (!at) return;
      const auto id = books[idx].adopted(books[idx].pending());
      if (!id) return;
      describe(statuses[idx], staged_design[idx]);
      std::cout << fmt::format("shaper: joint {}: change {} in effect from tick {}", j, id, *at)
                << std::endl;
      answer(j, id, msg::CHANGE_ACCEPTED, *at, "");
    };
    while (!shutdown.wait_for(10ms)) {
      msg::ParameterChange m;
      while (change_reader.take(m)) {
        const int j = m.joint();
        if (m.kind() != msg::CHANGE_SHAPER || j < 1 || j > 6 ||
            !channels[static_cast<size_t>(j - 1)])
          continue;
        const auto idx = static_cast<size_t>(j - 1);
        if (!books[idx].judge(m.request_id())) continue;  // a re-send of the one judged last
        auto d = bs::evaluate_shaper_change(
            setups[idx], {m.shaper_type().to_string(), m.shaper_auto(), m.omega_rad_s(), m.zeta()});
        std::optional<bolter::shaping::SampledShaper> next;
        if (d.accepted && d.shaper) {
          try {
            next.emplace(*d.shaper, setups[idx].ts_s);
          } catch (const std::exception& e) {
            d.accepted = false;
            d.reason = e.what();
          }
        }
        if (!d.accepted) {
          spdlog::warn("shaper: joint {}: change {} from '{}' refused: {}", j, m.request_id(),
                       m.source(), d.reason);
          answer(j, m.request_id(), msg::CHANGE_REFUSED, 0, d.reason);
          continue;
        }
        // As the controllers' bumpless transfer: the difference decays in 50 ms.
        const double decay = std::exp(-setups[idx].ts_s / 0.05);
        // A change taken over meanwhile is answered first (the answer names it, not this one).
        for (;;) {
          report_switch(j);
          lock.lock();
          if (channels[idx]->switches() == switches_seen[idx]) break;
          lock.unlock();
        }
        const bool replaced = channels[idx]->staged();
        channels[idx]->stage(next, m.at_tick(), decay);  // `next`: what it replaced, freed here
        lock.unlock();
        if (const auto superseded = books[idx].stage(m.request_id(), replaced))
          answer(j, superseded, msg::CHANGE_REFUSED, 0,
                 bs::ChangeBook::superseded_reason(m.request_id()));
        staged_design[idx] = d.shaper;
        std::cout << fmt::format("shaper: joint {}: change {} from '{}' accepted: {}", j,
                                 m.request_id(), m.source(), d.summary)
                  << std::endl;
        answer(j, m.request_id(), msg::CHANGE_PENDING, m.at_tick(), "");
      }
      for (int j : joints)
        if (books[static_cast<size_t>(j - 1)].pending()) report_switch(j);
      if (std::chrono::steady_clock::now() >= next_beat) {
        next_beat += 1s;
        bolter::app::watchdog().kick();
        heartbeat.beat(msg::HEALTH_OK, "");
      }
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
