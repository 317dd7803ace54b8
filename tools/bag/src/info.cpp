#include <fmt/format.h>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/bag/replay_policy.hpp"

namespace bolter::bag {

// Every text of the recording is shown through printable(): a recording from elsewhere may hold
// terminal control sequences or bytes that are not UTF-8.
std::string format_info(const Recording& bag, const recorder::BagStats& stats) {
  std::string out;
  const auto meta = bag.metadata();
  auto get = [&](const std::string& k) {
    const auto it = meta.find(k);
    return it == meta.end() ? std::string("-") : printable(it->second, 256);
  };
  const auto p = [](const std::string& s) { return printable(s, 256); };
  out += fmt::format("file:      {}\n", bag.file().string());
  out += fmt::format("state:     {}\n", bag.complete()
                                            ? "complete"
                                            : "INCOMPLETE (the recorder did not finish: readable "
                                              "up to its last committed batch)");
  out += fmt::format("software:  {}\n", get("software_version"));
  out += fmt::format("recorder:  {} (domain {}) on {}\n", get("recorder_vendor"), get("dds_domain"),
                     get("host"));
  out += fmt::format("mode:      {}\n", get("mode"));
  for (const auto& f : bag.files())
    out += fmt::format("{:<10} {} ({} bytes)\n", p(f.role) + ":", p(f.path), f.content.size());
  out += fmt::format("samples:   {} over {:.3f} s\n", stats.samples, stats.duration_s());
  for (const auto& [k, v] : meta)
    if (k != "software_version" && k != "recorder_vendor" && k != "dds_domain" && k != "host" &&
        k != "mode" && k != "tunings" && k != "deployment")
      out += fmt::format("{:<10} {}\n", p(k) + ":", printable(v, 4096));
  if (meta.count("tunings")) out += "tunings:\n" + printable(meta.at("tunings"), 16384, true);
  out += fmt::format("\n{:<26} {:<30} {:>9} {:>10} {:>9} {:>8} {:>8} {:>8}\n", "topic", "type",
                     "count", "rate Hz", "bytes", "writers", "missed", "repeats");
  for (const auto& t : stats.topics) {
    std::uint64_t repeated = 0;
    for (const auto& s : t.streams) repeated += s.repeated;
    out += fmt::format("{:<26} {:<30} {:>9} {:>10.1f} {:>9} {:>8} {:>8} {:>8}\n", p(t.name),
                       p(t.type_name), t.count, t.rate_hz(), t.bytes, t.writers, t.missing(),
                       repeated);
  }
  std::string gaps;
  for (const auto& t : stats.topics)
    for (const auto& s : t.streams)
      if (s.missing > 0 || s.first_seq > 1)
        gaps += fmt::format("  {} writer {}{}: seq {}..{}, {} recorded, {} missed in {} gap(s){}\n",
                            p(t.name), p(s.writer_guid), s.key.empty() ? "" : " key " + p(s.key),
                            s.first_seq, s.last_seq, s.count, s.missing, s.gaps,
                            s.first_seq > 1
                                ? fmt::format(" (first {} before the recording)", s.first_seq - 1)
                                : "");
  out += gaps.empty() ? "\nno missed samples (every writer's seq numbers are contiguous)\n"
                      : "\nwriters with missed samples:\n" + gaps;
  return out;
}

}  // namespace bolter::bag
