// bolter-bag: look into, export, play back and replay-check recordings of bolter-recorder.
//
//   bolter-bag info RECORDING
//   bolter-bag export RECORDING --topic T [--fields a,b] [--key 3] [--out F.csv] [--plot F.png]
//   bolter-bag export RECORDING --format mcap --out F.mcap [--compression zstd|none]
//   bolter-bag play RECORDING [--rate F] [--start S] [--end S] [--topics a,b] [--loop] [--reliable]
//   bolter-bag check RECORDING [--tolerance X] [--params F] [--deployment F] [--work-dir D]
//   bolter-bag check-component RECORDING --joint J [--tolerance X] [--params F]
//   bolter-bag clearance RECORDING [--at-least M]   (a two-boom recording)
//   bolter-bag feed-changes RECORDING   (inside check's replay run)
//
// Exit status: 0 ok / equal; 1 check diverged (clearance: closer than --at-least); 2 bad input
// (unreadable, foreign, truncated file; bad option); 3 the replay run failed. See
// tools/bag/README.md.
#include <fmt/format.h>
#include <unistd.h>
#include <bolter/log/log.hpp>

#include <bolter/transport/cli.hpp>
#include <bolter/transport/transport.hpp>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/bag/export_mcap.hpp"
#include "bolter/config/params.hpp"
#include "bolter/recorder/bag_stats.hpp"
#include "bolter/services/profile_options.hpp"
#include "cli_support.hpp"

namespace bb = bolter::bag;
namespace br = bolter::recorder;
namespace bs = bolter::services;
namespace bt = bolter::transport;
namespace fs = std::filesystem;

namespace {

using namespace bolter::bag::cli;

int run(int argc, char** argv) {
  CLI::App app{"bolter-bag: inspect, export, play and replay-check bolter recordings"};
  bolter::log::Program log_program{"bolter-bag"};
  bolter::log::add_options(app, log_program);
  app.require_subcommand(1);
  std::string file;
  bool no_progress = false;
  app.add_flag("--no-progress", no_progress, "No progress display on stderr");

  auto* info = app.add_subcommand("info", "Topics, types, counts, duration, rates, missed samples");
  info->add_option("recording", file, "The recording")->required();

  auto* exp = app.add_subcommand(
      "export", "CSV of one topic, every field flattened; --plot; or every topic as MCAP");
  exp->add_option("recording", file, "The recording")->required();
  std::string topic, out_csv, plot_png, key, format = "csv", compression = "zstd";
  std::vector<std::string> fields, plot_fields;
  exp->add_option("--format", format, "csv (one topic) or mcap (every topic, --out required)")
      ->check(CLI::IsMember({"csv", "mcap"}));
  exp->add_option("--compression", compression, "MCAP chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}));
  exp->add_option("--topic,-t", topic, "The topic (CSV)");
  exp->add_option("--fields", fields, "Only these flat fields (e.g. position,header.tick)")
      ->delimiter(',');
  exp->add_option("--key", key, "Only this instance (joint id, service name)");
  exp->add_option("--out,-o", out_csv, "CSV file (default: stdout)");
  exp->add_option("--plot", plot_png, "Also plot --plot-fields (or --fields) into this PNG");
  exp->add_option("--plot-fields", plot_fields, "Fields to plot")->delimiter(',');

  auto* pl = app.add_subcommand("play", "Republish with the recorded timing (either vendor)");
  pl->add_option("recording", file, "The recording")->required();
  bt::ParticipantOptions popts;
  popts.name = "bolter-bag-play";
  bt::add_transport_options(*pl, popts);
  PlayOptions po;
  pl->add_option("--rate", po.rate, "Speed factor (2 = twice as fast)")->check(CLI::PositiveNumber);
  pl->add_option("--start", po.start_s, "Start at this many seconds into the recording")
      ->check(CLI::NonNegativeNumber);
  pl->add_option("--end", po.end_s, "Stop at this many seconds into the recording (0 = end)")
      ->check(CLI::NonNegativeNumber);
  pl->add_option("--topics", po.topics, "Only these topics")->delimiter(',');
  pl->add_flag("--loop", po.loop, "Start over at the end (until Ctrl-C)");
  pl->add_flag("--reliable", po.reliable,
               "Publish every topic reliably with keep-all history (the control streams too), "
               "so that a reliable reader, e.g. bolter-recorder --reliable-control, gets every "
               "sample; best-effort readers still match");
  pl->add_option("--wait-ms", po.wait_ms, "Discovery time before the first sample")
      ->check(CLI::NonNegativeNumber);
  bs::ProfileOptions play_profile(*pl, {});  // view_rate_hz: the view topics played
  std::string play_netns;
  pl->add_option("--netns", play_netns,
                 "Play into this named network namespace, where a `bolter-launch --netns NAME` "
                 "system runs (default: the current one when isolated, else a private one)");

  auto* ck = app.add_subcommand(
      "check", "Replay the recorded goals into a fresh lockstep system and compare");
  ck->add_option("recording", file, "The recording (lockstep)")->required();
  CheckOptions co;
  ck->add_option("--tolerance", co.tolerance, "Largest accepted |difference| (0 = exact)")
      ->check(CLI::NonNegativeNumber);
  ck->add_option("--params", co.params, "Parameter file instead of the recorded one")
      ->check(CLI::ExistingFile);
  ck->add_option("--deployment", co.deployment, "Deployment instead of the recorded one")
      ->check(CLI::ExistingFile);
  ck->add_option("--work-dir", co.work_dir, "Keep the replay (deployment, scenario, bag) here");
  ck->add_option("--launcher", co.launcher, "bolter-launch binary");
  ck->add_flag("--keep", co.keep, "Keep the temporary work directory");
  auto* cc = app.add_subcommand(
      "check-component",
      "Feed one joint controller its recorded inputs in lockstep and compare its commands");
  cc->add_option("recording", file, "The recording (lockstep, with bolter/reference)")->required();
  ComponentOptions cco;
  cc->add_option("--joint", cco.joint, "The controller's joint")
      ->required()
      ->check(CLI::Range(1, 6));
  cc->add_option("--tolerance", cco.tolerance, "Largest accepted |difference| (0 = exact)")
      ->check(CLI::NonNegativeNumber);
  cc->add_option("--params", cco.params, "Parameter file instead of the recorded one")
      ->check(CLI::ExistingFile);
  cc->add_option("--controller", cco.controller, "bolter-joint-controller binary");
  cc->add_option("--work-dir", cco.work_dir, "Keep the controller log and its commands here");
  auto* cl = app.add_subcommand(
      "clearance",
      "How close a two-boom recording's booms came: the least distance between their links");
  cl->add_option("recording", file, "The recording (both booms' joint states and the geometry)")
      ->required();
  double at_least_m = 0.0;
  cl->add_option("--at-least", at_least_m,
                 "Exit 1 when the booms came closer than this, m (e.g. the planner's "
                 "--clearance)")
      ->check(CLI::NonNegativeNumber);
  auto* fc = app.add_subcommand(
      "feed-changes",
      "Inside a replay run (check starts it): send the recorded parameter changes, each for the "
      "tick it took effect at in the recording");
  fc->add_option("recording", file, "The recording (lockstep)")->required();
  // The launcher gives every process of a run the deployment's common arguments first, before
  // `feed-changes`: accepted here, hidden, and unused (the services judge the changes on their
  // own parameter file and profile).
  std::string run_params, run_profile;
  app.add_option("--params", run_params, "A run's parameter file (feed-changes: unused)")
      ->group("");
  app.add_option("--profile", run_profile, "A run's transport profile (feed-changes: unused)")
      ->group("");
  bt::ParticipantOptions feed_popts;
  feed_popts.name = "bolter-bag-feed-changes";
  bt::add_transport_options(*fc, feed_popts);
  fc->fallthrough();  // --log-level after the subcommand
  FeedOptions fo;
  fc->add_option("--answer-timeout-ms", fo.answer_timeout_ms,
                 "How long a service may take to answer a change, ms")
      ->check(CLI::PositiveNumber);
  if (auto rc = bolter::log::parse(app, log_program, argc, argv)) return *rc;
  bolter::log::init(log_program);
  // Only a replay run's feeder takes them: given to another subcommand they would be ignored.
  if (!fc->parsed() && (!run_params.empty() || !run_profile.empty())) {
    spdlog::error(
        "--params and --profile before the subcommand belong to feed-changes (check "
        "and check-component take --params after theirs)");
    return kExitBadInput;
  }

  const bool show = !no_progress;
  try {
    // The one place that knows the formats: the content decides (bag or MCAP).
    const auto recording = br::open_recording(file);
    const br::Recording& bag = *recording;
    if (info->parsed()) {
      const auto stats = br::analyze(bag, progress_printer("reading", show));
      std::cout << bb::format_info(bag, stats);
      return 0;
    }
    if (exp->parsed() && format == "mcap") {
      if (out_csv.empty()) throw br::BagError("--format mcap needs --out FILE.mcap");
      if (!topic.empty() || !fields.empty() || !key.empty() || !plot_png.empty())
        throw br::BagError(
            "--format mcap exports every topic whole: drop --topic, --fields, "
            "--key and --plot");
      bb::McapExportOptions mo;
      mo.compression = compression == "none" ? bolter::mcap::Compression::kNone
                                             : bolter::mcap::Compression::kZstd;
      const auto n = bb::export_mcap(bag, out_csv, mo, progress_printer("exported", show));
      std::cerr << fmt::format("bolter-bag: {} messages -> {}\n", n, out_csv);
      return 0;
    }
    if (exp->parsed()) {
      if (topic.empty()) throw br::BagError("export needs --topic (or --format mcap)");
      bb::ExportOptions eo;
      eo.fields = fields;
      if (!key.empty()) eo.key = key;
      if (!plot_png.empty() && out_csv.empty())
        throw br::BagError("--plot needs --out (the CSV gnuplot reads)");
      std::uint64_t rows = 0;
      if (out_csv.empty()) {
        rows = bb::export_csv(bag, topic, std::cout, eo, progress_printer("exported", show));
      } else {
        std::ofstream out(out_csv);
        if (!out) throw br::BagError(out_csv + ": cannot write");
        rows = bb::export_csv(bag, topic, out, eo, progress_printer("exported", show));
        std::cerr << fmt::format("bolter-bag: {} rows of {} -> {}\n", rows, topic, out_csv);
      }
      if (!plot_png.empty()) {
        const auto pf = plot_fields.empty() ? fields : plot_fields;
        if (pf.empty()) throw br::BagError("--plot needs --plot-fields or --fields");
        if (!plot_fields.empty()) {  // the CSV must hold exactly the plotted fields
          eo.fields = plot_fields;
          std::ofstream out(out_csv);
          bb::export_csv(bag, topic, out, eo);
        }
        bb::plot_csv(out_csv, pf, plot_png, fmt::format("{}: {}", file, topic));
        std::cerr << "bolter-bag: plot -> " << plot_png << "\n";
      }
      return 0;
    }
    if (pl->parsed()) {
      // DDS traffic stays in a network namespace: the named one asked for, the isolated one
      // this runs in, or a fresh private one (then nobody else sees the samples: a dry run).
      const char* inside = std::getenv("BOLTER_ISOLATED_NETNS");
      const char* in_named = std::getenv("BOLTER_NETNS");
      const bool joined =
          play_netns.empty() ? inside && *inside : in_named && play_netns == in_named;
      if (!joined) {
        std::vector<std::string> args = {
            sibling_binary("tools/launcher/bolter-launch", "bolter-launch"), "attach",
            play_netns.empty() ? "--private" : play_netns, "--",
            fs::read_symlink("/proc/self/exe").string()};
        for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
        if (play_netns.empty())
          std::cerr << "bolter-bag play: into a private network namespace of its own (nobody "
                       "else sees the samples; --netns NAME plays into a running system's)\n";
        std::vector<char*> cargs;
        for (auto& a : args) cargs.push_back(a.data());
        cargs.push_back(nullptr);
        ::execvp(cargs[0], cargs.data());
        throw br::BagError("cannot run " + args[0] + ": " + std::strerror(errno));
      }
      bt::ShutdownSignal shutdown;
      po.progress = show;
      po.profile = play_profile.resolve();
      if (po.end_s > 0 && po.end_s <= po.start_s) throw br::BagError("--end must be after --start");
      return play(bag, popts, po, shutdown);
    }
    if (cl->parsed()) {
      const auto r = bb::recorded_clearance(bag, progress_printer("ticks", show));
      std::cout << bb::format_clearance(r);
      if (r.least_m >= at_least_m) return 0;
      std::cout << fmt::format("closer than {} m\n", at_least_m);
      return kExitDiverged;
    }
    if (fc->parsed()) {
      bt::ShutdownSignal shutdown;
      return feed_changes(bag, feed_popts, fo, shutdown);
    }
    if (cc->parsed()) {
      cco.progress = show;
      return check_component(bag, cco);
    }
    co.progress = show;
    return check(bag, co);
  } catch (const br::BagError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const bolter::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
}
