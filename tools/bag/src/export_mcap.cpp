#include "bolter/bag/export_mcap.hpp"

#include <fmt/format.h>

#include <map>
#include <string>

#include "bolter/recorder/idl_text.hpp"

namespace bolter::bag {

std::uint64_t export_mcap(const BagReader& bag, const fs::path& out,
                          const McapExportOptions& options, const Progress& progress) {
  mcap::WriterOptions wo;
  wo.library = fmt::format("bolter-bag {}", recorder::software_version());
  wo.compression = options.compression;
  wo.chunk_size = options.chunk_size;
  mcap::Writer w(out, wo);

  // One schema per recorded type (the IDL text the recording stores for it) and one channel
  // per writer of a topic, as bolter-recorder --format mcap writes them (McapStore). Samples
  // are CDR with the 4-byte encapsulation header: the registry's "cdr" message encoding.
  std::map<std::string, std::uint16_t> schema_of_type;
  std::map<std::int64_t, const recorder::TopicRow*> topic_of_id;
  const auto topics = bag.topics();
  for (const auto& t : topics) {
    auto [it, fresh] = schema_of_type.try_emplace(t.type_name, 0);
    if (fresh) it->second = w.add_schema(t.type_name, "omgidl", t.idl);
    topic_of_id[t.id] = &t;
  }
  std::map<std::int64_t, std::uint16_t> channel_of_writer;
  for (const auto& wr : bag.writers()) {
    const auto t = topic_of_id.find(wr.topic_id);
    if (t == topic_of_id.end())
      throw recorder::BagError(
          fmt::format("{}: writer {} names topic id {}, which the "
                      "recording does not list",
                      bag.file().string(), wr.guid, wr.topic_id));
    channel_of_writer[wr.id] =
        w.add_channel(schema_of_type.at(t->second->type_name), t->second->name, "cdr",
                      {{"qos", t->second->qos}, {"writer_guid", wr.guid}});
  }

  w.write_metadata("bolter.run", bag.metadata());
  w.write_metadata("bolter.recording", bag.format_info());
  for (const auto& f : bag.files())
    w.write_metadata("bolter.file." + f.role, {{"path", f.path}, {"content", f.content}});

  const auto total = static_cast<std::uint64_t>(bag.sample_count());
  std::uint64_t n = 0;
  bag.for_each_sample({}, [&](const recorder::SampleView& v) {
    const auto c = channel_of_writer.find(v.writer_id);
    if (c == channel_of_writer.end())
      throw recorder::BagError(
          fmt::format("{}: sample {} names writer id {}, which the "
                      "recording does not list",
                      bag.file().string(), v.id, v.writer_id));
    w.write_message(c->second, static_cast<std::uint32_t>(v.seq.value_or(0)),
                    static_cast<std::uint64_t>(v.receive_ns),
                    static_cast<std::uint64_t>(v.source_ns),
                    {reinterpret_cast<const std::uint8_t*>(v.data.data()), v.data.size()});
    if (progress && ++n % 20000 == 0) progress(n, total);
    return true;
  });
  w.close();
  if (progress) progress(w.statistics().message_count, total);
  return w.statistics().message_count;
}

}  // namespace bolter::bag
