#pragma once
// An MCAP reader (MCAP format specification, major version 0) for files from anywhere: every
// length is checked against the file and against limits before anything is allocated, and each
// error names the record and its byte offset. No DDS.
//
//   mcap::Reader r("run.mcap");
//   for (const auto& [id, ch] : r.channels()) ...;
//   r.for_each_message([](const mcap::Message& m) { ...; return true; });
//
// Two ways through a file:
//   indexed  - the file ends in Footer + magic and its footer names a summary section: schemas,
//              channels, chunk indexes, metadata and attachment indexes come from the summary
//              (spec "Summary Section"); messages are yielded in log-time order (chunks by
//              message_start_time; a run of chunks whose time ranges overlap is read together
//              and its messages stably sorted by log_time, so equal times keep file order).
//              Messages outside chunks are not indexed (spec "Use of chunk records"): not read.
//   scan     - no summary (a recorder killed before its clean stop writes none): the data
//              section is read record by record from the Header to its Data End (spec "Data
//              Section"), messages are yielded in file order. A last record cut by the end of the
//              file is not committed data: the scan stops before it and truncated_at() says where.
// Unknown opcodes (spec "Records": 0x80-0xFF are private, others reserved) are skipped in
// both, and unknown fields at the end of a known record (records may be extended) ignored.
// Compression: "" and "zstd"; "lz4" and others are refused by name.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace bolter::mcap {

namespace detail {
class Cursor;
}

// Not an MCAP file, a malformed or truncated record, a failed CRC, a limit exceeded, an
// unsupported compression. The message names the file, the record and its byte offset.
class ReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReaderLimits {
  std::uint64_t max_chunk_uncompressed = std::uint64_t{256} << 20;  // the writer closes at 1 MiB
  std::uint64_t max_overlap_bytes = std::uint64_t{1} << 30;  // chunks read together (indexed)
  // The sum of every chunk's uncompressed_size (a small file of highly compressed chunks must
  // not cost hours of decompression).
  std::uint64_t max_total_uncompressed = std::uint64_t{64} << 30;
  std::size_t max_records = std::size_t{1} << 24;  // schemas + channels + metadata ...
};

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding;
  std::vector<std::uint8_t> data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

// Valid during the callback only.
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::span<const std::uint8_t> data;
};

struct Metadata {
  std::string name;
  std::map<std::string, std::string> entries;
};

struct Attachment {
  std::uint64_t log_time = 0, create_time = 0;
  std::string name, media_type;
  std::vector<std::uint8_t> data;
};

class Reader {
 public:
  // Maps the file read-only and reads its structure (not the messages).
  explicit Reader(const std::filesystem::path& file, ReaderLimits limits = {});
  // The same over bytes in memory (kept by the reader); `name` stands for the file in errors.
  Reader(std::vector<std::uint8_t> bytes, std::string name, ReaderLimits limits = {});
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  bool indexed() const { return indexed_; }  // summary read (else: scanned)
  // The offset of a record cut by the end of the file (scan only), else nullopt.
  std::optional<std::uint64_t> truncated_at() const { return truncated_at_; }
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const std::vector<Metadata>& metadata() const { return metadata_; }
  const std::vector<Attachment>& attachments() const { return attachments_; }
  // The number of Message records (counted when the structure is read).
  std::uint64_t message_count() const { return message_count_; }

  // kLogTime: log-time order when indexed (file order after a scan: without indexes the time
  // ranges of the chunks are unknown). kFile: the order of the records in the file.
  enum class Order { kLogTime, kFile };
  // Every message; return false to stop. Decompresses and CRC-checks each chunk as it goes;
  // throws ReadError.
  void for_each_message(const std::function<bool(const Message&)>& f,
                        Order order = Order::kLogTime) const;

 private:
  struct ChunkRef {
    std::uint64_t offset = 0;  // of the Chunk record (or of a Message outside chunks)
    std::uint64_t start = 0, end = 0;
    bool loose_message = false;
  };
  void open();
  void read_summary(std::uint64_t summary_start, std::uint64_t summary_offset_start);
  void scan();
  void check_data_crc(std::uint64_t data_end_offset, std::uint32_t crc) const;
  std::vector<std::uint8_t> chunk_records(std::uint64_t offset) const;
  void index_chunk(std::uint64_t offset, bool take_records);
  void add_chunk(std::uint64_t offset, std::uint64_t start, std::uint64_t end);
  void take_schema(detail::Cursor& c);
  void take_channel(detail::Cursor& c);

  std::string name_;
  ReaderLimits limits_;
  std::vector<std::uint8_t> owned_;
  void* map_ = nullptr;
  std::span<const std::uint8_t> file_;
  bool indexed_ = false;
  std::optional<std::uint64_t> truncated_at_;
  std::string profile_, library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<Metadata> metadata_;
  std::vector<Attachment> attachments_;
  std::vector<ChunkRef> chunks_;
  std::uint64_t message_count_ = 0;
  std::uint64_t total_uncompressed_ = 0;
};

}  // namespace bolter::mcap
