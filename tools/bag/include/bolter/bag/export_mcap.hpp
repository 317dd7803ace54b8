#pragma once
// A recording (bag) as an MCAP file: one channel per writer of each recorded topic (metadata
// qos, writer_guid) with the topic type's IDL as schema (`omgidl`) and the samples' CDR bytes
// as messages (`cdr`), the run's metadata and stored files as MCAP Metadata records: the
// layout bolter-recorder --format mcap writes (bolter/recorder/mcap_store.hpp). No DDS.
#include <cstdint>
#include <filesystem>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/mcap/writer.hpp"

namespace bolter::bag {

struct McapExportOptions {
  mcap::Compression compression = mcap::Compression::kZstd;
  std::size_t chunk_size = std::size_t{1} << 20;
};

// Writes every sample of `bag` in receive order: log_time = receive time, publish_time = the
// sample's source time stamp, sequence = the low 32 bits of header.seq (0 without a header).
// Metadata records: "bolter.run" and "bolter.run.start" (the bag's metadata table, as the
// recorder writes them), "bolter.recording" (the bag's format table) and one
// "bolter.file.ROLE" per stored file ({path, content}). Returns the number of messages; throws
// recorder::BagError naming the file.
std::uint64_t export_mcap(const Recording& bag, const fs::path& out,
                          const McapExportOptions& options = {}, const Progress& progress = {});

}  // namespace bolter::bag
