#pragma once
// An MCAP writer (MCAP format specification, major version 0): the records bolter's recordings
// need, written in one pass with chunks, message indexes and a summary section, so that
// indexed readers (Foxglove, the mcap CLI, @mcap/core) can seek by time and topic. No DDS.
//
//   mcap::Writer w("run.mcap", {.library = "bolter 0.9"});
//   auto s = w.add_schema("bolter::msg::JointState", "omgidl", idl_text);
//   auto c = w.add_channel(s, "bolter/joint_state/1", "cdr");
//   w.write_message(c, seq, log_time_ns, publish_time_ns, cdr_bytes);
//   w.write_metadata("deployment", {{"file", "local.yaml"}});
//   w.close();  // data end, summary, summary offsets, footer
//
// The layout written (spec "Multiple Messages with Chunk Indices"):
//   Magic Header [Chunk MessageIndex...]... Metadata... DataEnd
//   Schema... Channel... ChunkIndex... MetadataIndex... Statistics SummaryOffset... Footer Magic
// Schema and Channel records go into the chunk in which they are first used and again into the
// summary. Each Chunk holds its records' uncompressed CRC32; DataEnd and Footer hold the CRC32s
// of the data and the summary sections.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bolter::mcap {

enum class Compression { kNone, kZstd };

struct WriterOptions {
  std::string profile;  // Header.profile: "" (no well-known profile)
  std::string library;  // Header.library: the writing program and version
  Compression compression = Compression::kZstd;
  std::size_t chunk_size = std::size_t{1} << 20;  // uncompressed record bytes that close a chunk
  int zstd_level = 3;                             // zstd's default: fast, and a good ratio on CDR
};

// The file cannot be opened or written, or a call breaks the format's rules (an unknown schema
// or channel id, more than 65535 schemas or channels, a call after close()). Says which.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;  // earliest log_time, 0 without messages
  std::uint64_t message_end_time = 0;    // latest log_time
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

class Writer {
 public:
  // Creates (truncates) the file and writes the magic and the Header record.
  explicit Writer(std::filesystem::path file, WriterOptions options = {});
  // Closes the file if close() was not called; a failure there is lost (call close() to see it).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Returns the new schema's id (1, 2, ...; 0 means "no schema" in a channel).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  // schema_id 0 (no schema) or an id add_schema returned. Returns the channel's id (0, 1, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, std::span<const std::uint8_t> data);
  // A Metadata record (name and string pairs), written to the data section outside chunks.
  void write_metadata(std::string_view name, const std::map<std::string, std::string>& entries);
  // Writes the open chunk and hands the file's bytes to the operating system: everything
  // written so far survives the death of the process (a reader streams it up to here).
  void flush();
  // Drops the messages of the open chunk (after a failed write: the file keeps what flush()
  // wrote). Never throws.
  void discard_chunk() noexcept;
  // Writes the open chunk, DataEnd, the summary, the summary offsets, Footer and magic.
  void close();

  const Statistics& statistics() const { return stats_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  struct ChannelInfo {
    std::uint16_t schema_id = 0;
    std::vector<std::uint8_t> record;  // the whole Channel record, for chunk and summary
    bool in_chunk = false;             // written to the chunk being filled
  };
  struct SchemaInfo {
    std::vector<std::uint8_t> record;
    bool in_chunk = false;
  };
  struct IndexEntry {
    std::uint64_t offset = 0, length = 0;
    std::string name;
  };

  void require_open(const char* call) const;
  void append_file(std::span<const std::uint8_t> bytes);
  void flush_chunk();
  void discard_chunk_records() noexcept;
  void write_summary_and_footer();

  std::filesystem::path file_;
  WriterOptions options_;
  std::ofstream out_;
  bool open_ = false;
  std::uint64_t offset_ = 0;    // bytes written so far
  std::uint32_t data_crc_ = 0;  // running CRC32 of everything before DataEnd

  std::vector<SchemaInfo> schemas_;    // id - 1
  std::vector<ChannelInfo> channels_;  // id
  std::vector<std::uint8_t> chunk_;    // uncompressed records of the chunk being filled
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<std::vector<std::uint8_t>> chunk_indexes_;  // ChunkIndex records for the summary
  std::vector<IndexEntry> metadata_indexes_;
  Statistics stats_;
};

}  // namespace bolter::mcap
