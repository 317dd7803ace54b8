#include "bolter/mcap/writer.hpp"

#include <fmt/format.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>

#include "opcodes.hpp"

namespace bolter::mcap {

namespace {

using namespace detail;  // the opcodes and the magic

void put_le(std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// One record being built: opcode, a uint64 length filled in by finish(), the content
// (spec "Serialization": little-endian integers, uint32-length-prefixed strings and maps).
class Record {
 public:
  explicit Record(std::uint8_t op) {
    b_.push_back(op);
    b_.resize(9);
  }
  Record& u8(std::uint8_t v) {
    b_.push_back(v);
    return *this;
  }
  Record& u16(std::uint16_t v) { return le(v, 2); }
  Record& u32(std::uint32_t v) { return le(v, 4); }
  Record& u64(std::uint64_t v) { return le(v, 8); }
  Record& bytes(std::span<const std::uint8_t> d) {
    b_.insert(b_.end(), d.begin(), d.end());
    return *this;
  }
  Record& str(std::string_view s) {  // String: uint32 byte length, UTF-8 bytes
    u32(static_cast<std::uint32_t>(s.size()));
    return bytes({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
  }
  // Map<string, string>: uint32 byte length of the entries, then key, value, key, value...
  Record& str_map(const std::map<std::string, std::string>& m) {
    const std::size_t at = begin_length();
    for (const auto& [k, v] : m) str(k).str(v);
    return end_length(at);
  }
  // Map<uint16, uint64> and Array<Tuple<Timestamp, uint64>> have the same framing.
  template <typename K>
  Record& pair_list(const std::vector<std::pair<K, std::uint64_t>>& m) {
    const std::size_t at = begin_length();
    for (const auto& [k, v] : m) le(k, sizeof(K)).u64(v);
    return end_length(at);
  }
  std::vector<std::uint8_t> finish() {
    const std::uint64_t n = b_.size() - 9;
    for (int i = 0; i < 8; ++i) b_[1 + i] = static_cast<std::uint8_t>(n >> (8 * i));
    return std::move(b_);
  }

 private:
  Record& le(std::uint64_t v, int n) {
    put_le(b_, v, n);
    return *this;
  }
  std::size_t begin_length() {
    b_.resize(b_.size() + 4);
    return b_.size();
  }
  Record& end_length(std::size_t at) {
    const auto n = static_cast<std::uint32_t>(b_.size() - at);
    for (int i = 0; i < 4; ++i) b_[at - 4 + i] = static_cast<std::uint8_t>(n >> (8 * i));
    return *this;
  }
  std::vector<std::uint8_t> b_;
};

std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> d) {
  // zlib's crc32 is the IEEE 802.3 CRC-32 the spec's CRC fields use; it takes uInt lengths.
  while (!d.empty()) {
    const std::size_t n = std::min<std::size_t>(d.size(), std::numeric_limits<uInt>::max());
    crc = static_cast<std::uint32_t>(::crc32(crc, d.data(), static_cast<uInt>(n)));
    d = d.subspan(n);
  }
  return crc;
}

const char* compression_name(Compression c) { return c == Compression::kZstd ? "zstd" : ""; }

}  // namespace

Writer::Writer(std::filesystem::path file, WriterOptions options)
    : file_(std::move(file)), options_(std::move(options)) {
  if (options_.chunk_size == 0) throw WriteError("mcap: chunk_size must be at least 1 byte");
  out_.open(file_, std::ios::binary | std::ios::trunc);
  if (!out_) throw WriteError(fmt::format("{}: cannot create the MCAP file", file_.string()));
  open_ = true;
  append_file(kMagic);
  append_file(Record(kHeader).str(options_.profile).str(options_.library).finish());
}

Writer::~Writer() {
  if (!open_) return;
  try {
    close();
  } catch (const WriteError&) {
    // Nothing to report to from a destructor; close() reports it to a caller that asks.
  }
}

void Writer::require_open(const char* call) const {
  if (!open_) throw WriteError(fmt::format("{}: {} after close()", file_.string(), call));
}

void Writer::append_file(std::span<const std::uint8_t> bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw WriteError(fmt::format("{}: write failed (disk full?)", file_.string()));
  offset_ += bytes.size();
  data_crc_ = crc32_update(data_crc_, bytes);
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding,
                                 std::string_view data) {
  require_open("add_schema");
  if (schemas_.size() >= 0xFFFF)
    throw WriteError(fmt::format("{}: more than 65535 schemas", file_.string()));
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 is "no schema"
  Record r(kSchema);
  r.u16(id).str(name).str(encoding);
  r.u32(static_cast<std::uint32_t>(data.size()))
      .bytes({reinterpret_cast<const std::uint8_t*>(data.data()), data.size()});
  schemas_.push_back({r.finish(), false});
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic,
                                  std::string_view message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  require_open("add_channel");
  if (schema_id > schemas_.size())
    throw WriteError(fmt::format("{}: channel '{}' names schema {}, which was never added",
                                 file_.string(), topic, schema_id));
  if (channels_.size() > 0xFFFF)
    throw WriteError(fmt::format("{}: more than 65536 channels", file_.string()));
  const auto id = static_cast<std::uint16_t>(channels_.size());
  Record r(kChannel);
  r.u16(id).u16(schema_id).str(topic).str(message_encoding).str_map(metadata);
  channels_.push_back({schema_id, r.finish(), false});
  return id;
}

void Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                           std::uint64_t publish_time, std::span<const std::uint8_t> data) {
  require_open("write_message");
  if (channel_id >= channels_.size())
    throw WriteError(fmt::format("{}: message on channel {}, which was never added", file_.string(),
                                 channel_id));
  // A chunk must hold (or follow) the Schema and Channel of each of its messages (spec "Chunk").
  auto& ch = channels_[channel_id];
  if (ch.schema_id != 0 && !schemas_[ch.schema_id - 1].in_chunk) {
    auto& s = schemas_[ch.schema_id - 1];
    chunk_.insert(chunk_.end(), s.record.begin(), s.record.end());
    s.in_chunk = true;
  }
  if (!ch.in_chunk) {
    chunk_.insert(chunk_.end(), ch.record.begin(), ch.record.end());
    ch.in_chunk = true;
  }
  // The Message record straight into the chunk (no record of its own per message: this is the
  // recorder's writer thread at every sample): opcode, length, channel, sequence, times, data.
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  chunk_.push_back(kMessage);
  put_le(chunk_, 2 + 4 + 8 + 8 + data.size(), 8);
  put_le(chunk_, channel_id, 2);
  put_le(chunk_, sequence, 4);
  put_le(chunk_, log_time, 8);
  put_le(chunk_, publish_time, 8);
  chunk_.insert(chunk_.end(), data.begin(), data.end());

  chunk_start_ = chunk_has_messages_ ? std::min(chunk_start_, log_time) : log_time;
  chunk_end_ = chunk_has_messages_ ? std::max(chunk_end_, log_time) : log_time;
  chunk_has_messages_ = true;
  stats_.message_start_time =
      stats_.message_count ? std::min(stats_.message_start_time, log_time) : log_time;
  stats_.message_end_time =
      stats_.message_count ? std::max(stats_.message_end_time, log_time) : log_time;
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::write_metadata(std::string_view name,
                            const std::map<std::string, std::string>& entries) {
  require_open("write_metadata");
  auto rec = Record(kMetadata).str(name).str_map(entries).finish();
  metadata_indexes_.push_back({offset_, rec.size(), std::string(name)});
  append_file(rec);
  ++stats_.metadata_count;
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  std::vector<std::uint8_t> packed;
  if (options_.compression == Compression::kZstd) {
    packed.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(packed.data(), packed.size(), chunk_.data(), chunk_.size(),
                                        options_.zstd_level);
    if (ZSTD_isError(n))
      throw WriteError(fmt::format("{}: zstd: {}", file_.string(), ZSTD_getErrorName(n)));
    packed.resize(n);
  }
  const std::span<const std::uint8_t> records = options_.compression == Compression::kZstd
                                                    ? std::span<const std::uint8_t>(packed)
                                                    : std::span<const std::uint8_t>(chunk_);
  const std::uint64_t start = chunk_has_messages_ ? chunk_start_ : 0;
  const std::uint64_t end = chunk_has_messages_ ? chunk_end_ : 0;
  Record c(kChunk);
  c.u64(start).u64(end).u64(chunk_.size()).u32(crc32_update(0, chunk_));
  c.str(compression_name(options_.compression)).u64(records.size()).bytes(records);
  const auto chunk_record = c.finish();
  const std::uint64_t chunk_offset = offset_;
  append_file(chunk_record);

  // One MessageIndex per channel with messages in the chunk, right after it (spec "Message
  // Index"); offsets are into the uncompressed records.
  std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    index_offsets.emplace_back(channel, offset_);
    append_file(Record(kMessageIndex).u16(channel).pair_list(entries).finish());
  }
  Record ci(kChunkIndex);
  ci.u64(start).u64(end).u64(chunk_offset).u64(chunk_record.size()).pair_list(index_offsets);
  ci.u64(offset_ - index_start).str(compression_name(options_.compression));
  ci.u64(records.size()).u64(chunk_.size());
  chunk_indexes_.push_back(ci.finish());
  ++stats_.chunk_count;
  discard_chunk_records();
}

void Writer::discard_chunk_records() noexcept {
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  for (auto& s : schemas_) s.in_chunk = false;
  for (auto& ch : channels_) ch.in_chunk = false;
}

void Writer::flush() {
  require_open("flush");
  flush_chunk();
  out_.flush();
  if (!out_) throw WriteError(fmt::format("{}: write failed (disk full?)", file_.string()));
}

void Writer::discard_chunk() noexcept {
  for (const auto& [channel, entries] : chunk_index_) {
    stats_.message_count -= entries.size();
    stats_.channel_message_counts[channel] -= entries.size();
  }
  discard_chunk_records();
}

void Writer::close() {
  if (!open_) return;
  flush_chunk();
  // DataEnd carries the CRC of every byte before it (spec "Data End").
  append_file(Record(kDataEnd).u32(data_crc_).finish());
  write_summary_and_footer();
  out_.close();
  open_ = false;
  if (out_.fail()) throw WriteError(fmt::format("{}: closing failed", file_.string()));
}

void Writer::write_summary_and_footer() {
  const std::uint64_t summary_start = offset_;
  std::uint32_t crc = 0;  // from the summary's first byte through Footer.summary_offset_start
  auto put = [&](std::span<const std::uint8_t> rec) {
    append_file(rec);
    crc = crc32_update(crc, rec);
  };
  // Grouped by opcode (spec "Summary Section"); Channels before Statistics, as its
  // channel_message_counts requires.
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  // group(op, items, record_of): the records of one opcode, and where they stand.
  auto group = [&](std::uint8_t op, const auto& items, auto record_of) {
    if (items.empty()) return;
    const std::uint64_t at = offset_;
    for (const auto& item : items) put(record_of(item));
    groups.emplace_back(op, at, offset_ - at);
  };
  const auto stored = [](const auto& item) -> const std::vector<std::uint8_t>& {
    return item.record;
  };
  const auto itself = [](const std::vector<std::uint8_t>& r) -> const std::vector<std::uint8_t>& {
    return r;
  };
  group(kSchema, schemas_, stored);
  group(kChannel, channels_, stored);
  group(kChunkIndex, chunk_indexes_, itself);
  group(kMetadataIndex, metadata_indexes_, [](const IndexEntry& m) {
    return Record(kMetadataIndex).u64(m.offset).u64(m.length).str(m.name).finish();
  });
  Record st(kStatistics);
  st.u64(stats_.message_count).u16(static_cast<std::uint16_t>(schemas_.size()));
  st.u32(static_cast<std::uint32_t>(channels_.size())).u32(0);  // no attachments
  st.u32(stats_.metadata_count).u32(stats_.chunk_count);
  st.u64(stats_.message_start_time).u64(stats_.message_end_time);
  st.pair_list(std::vector<std::pair<std::uint16_t, std::uint64_t>>(
      stats_.channel_message_counts.begin(), stats_.channel_message_counts.end()));
  const std::vector<std::vector<std::uint8_t>> statistics{st.finish()};
  group(kStatistics, statistics, itself);

  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [op, at, length] : groups)
    put(Record(kSummaryOffset).u8(op).u64(at).u64(length).finish());
  // Footer: opcode, length, summary_start, summary_offset_start, then the CRC of all that.
  auto footer = Record(kFooter).u64(summary_start).u64(summary_offset_start).u32(0).finish();
  crc = crc32_update(crc, std::span(footer).first(footer.size() - 4));
  for (int i = 0; i < 4; ++i)
    footer[footer.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  append_file(footer);
  append_file(kMagic);
}

}  // namespace bolter::mcap
