#include "bolter/bag/export_mcap.hpp"

#include <fmt/format.h>

#include <map>
#include <string>

#include "bolter/msgs/idl_text.hpp"
#include "bolter/recorder/mcap_store.hpp"

namespace bolter::bag {

std::uint64_t export_mcap(const Recording& bag, const fs::path& out,
                          const McapExportOptions& options, const Progress& progress) {
  // The recorder's own MCAP layout (recorder::McapStore), fed from the bag: the mapping of
  // topics, writers, samples, metadata and files to MCAP is declared there once.
  mcap::WriterOptions wo;
  wo.library = fmt::format("bolter-bag {}", msgs::software_version());
  wo.compression = options.compression;
  wo.chunk_size = options.chunk_size;
  recorder::McapStore store(out, /*overwrite=*/true, wo);
  for (const auto& [k, v] : bag.metadata()) store.set_metadata(k, v);
  store.add_metadata("bolter.recording", bag.format_info());
  for (const auto& f : bag.files()) store.add_file(f.role, f.path, f.content);

  std::map<std::int64_t, std::int64_t> topic_in_store, writer_in_store;  // bag id -> store id
  for (const auto& t : bag.topics())
    topic_in_store[t.id] = store.add_topic(t.name, t.type_name, t.idl, t.qos);
  for (const auto& wr : bag.writers()) {
    const auto t = topic_in_store.find(wr.topic_id);
    if (t == topic_in_store.end())
      throw recorder::BagError(
          fmt::format("{}: writer {} names topic id {}, which the "
                      "recording does not list",
                      bag.file().string(), wr.guid, wr.topic_id));
    writer_in_store[wr.id] = store.add_writer(t->second, wr.guid);
  }

  const auto total = static_cast<std::uint64_t>(bag.sample_count());
  std::uint64_t n = 0;
  store.begin();
  bag.for_each_sample({}, [&](const recorder::SampleView& v) {
    const auto w = writer_in_store.find(v.writer_id);
    const auto t = topic_in_store.find(v.topic_id);
    if (w == writer_in_store.end() || t == topic_in_store.end())
      throw recorder::BagError(
          fmt::format("{}: sample {} names writer id {} of topic id {}, "
                      "which the recording does not list",
                      bag.file().string(), v.id, v.writer_id, v.topic_id));
    store.add_sample({t->second, w->second, v.source_ns, v.receive_ns, v.seq, v.tick, v.data});
    if (++n % 20000 == 0 && progress) progress(n, total);
    return true;
  });
  store.commit();
  store.finish();
  if (progress) progress(n, total);
  return n;
}

}  // namespace bolter::bag
