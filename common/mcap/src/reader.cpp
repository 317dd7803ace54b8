#include "bolter/mcap/reader.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <limits>
#include <set>

#include "record_cursor.hpp"

namespace bolter::mcap {

namespace {

using detail::Cursor;
using detail::kMagic;
using detail::Op;

// Spec "Footer": opcode, uint64 length 20, summary_start, summary_offset_start, summary_crc.
constexpr std::uint64_t kFooterRecord = 1 + 8 + 8 + 8 + 4;
constexpr std::uint64_t kRecordHead = 1 + 8;  // opcode, uint64 length (spec "Records")

std::uint32_t crc32_of(std::span<const std::uint8_t> d) {
  std::uint32_t crc = 0;
  while (!d.empty()) {  // zlib's crc32: the IEEE 802.3 CRC-32 of the spec's CRC fields
    const std::size_t n = std::min<std::size_t>(d.size(), std::numeric_limits<uInt>::max());
    crc = static_cast<std::uint32_t>(::crc32(crc, d.data(), static_cast<uInt>(n)));
    d = d.subspan(n);
  }
  return crc;
}

bool magic_at(std::span<const std::uint8_t> f, std::uint64_t at) {
  return f.size() >= at + kMagic.size() && std::equal(kMagic.begin(), kMagic.end(), f.begin() + at);
}

}  // namespace

Reader::Reader(const std::filesystem::path& file, ReaderLimits limits)
    : name_(file.string()), limits_(limits) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ReadError(fmt::format("{}: cannot open: {}", name_, std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw ReadError(fmt::format("{}: not a regular file", name_));
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > 0) {
    map_ = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (map_ == MAP_FAILED) {
      map_ = nullptr;
      ::close(fd);
      throw ReadError(fmt::format("{}: cannot map: {}", name_, std::strerror(errno)));
    }
    file_ = {static_cast<const std::uint8_t*>(map_), size};
  }
  ::close(fd);
  try {
    open();
  } catch (...) {
    if (map_) ::munmap(map_, file_.size());
    throw;
  }
}

Reader::Reader(std::vector<std::uint8_t> bytes, std::string name, ReaderLimits limits)
    : name_(std::move(name)), limits_(limits), owned_(std::move(bytes)) {
  file_ = owned_;
  open();
}

Reader::~Reader() {
  if (map_) ::munmap(map_, file_.size());
}

// Spec "Magic", "Header", "Footer": the magic opens every file and the Header follows it; a file
// that also ends in Footer + magic and whose footer names a summary is read through the summary.
void Reader::open() {
  if (!magic_at(file_, 0))
    throw ReadError(fmt::format("{}: not an MCAP file (no MCAP magic at offset 0; {} bytes)", name_,
                                file_.size()));
  if (file_.size() < kMagic.size() + kRecordHead)
    throw ReadError(
        fmt::format("{}: truncated: the file ends inside its Header record (offset 8, "
                    "{} bytes in all)",
                    name_, file_.size()));
  {
    auto [op, c] = detail::record_at(file_, kMagic.size(), name_, limits_);
    if (op != Op::kHeader)
      throw ReadError(fmt::format("{}: the record at offset 8 is opcode 0x{:02x}, not a Header",
                                  name_, static_cast<unsigned>(op)));
    profile_ = c.str("profile");
    library_ = c.str("library");
  }
  const std::uint64_t size = file_.size();
  if (size >= 2 * kMagic.size() + kRecordHead + kFooterRecord && magic_at(file_, size - 8)) {
    const std::uint64_t at = size - kMagic.size() - kFooterRecord;
    auto [op, c] = detail::record_at(file_, at, name_, limits_);
    if (op != Op::kFooter || c.remaining() != kFooterRecord - kRecordHead)
      throw ReadError(fmt::format(
          "{}: the file ends in the MCAP magic but offset {} holds no Footer record", name_, at));
    const auto summary_start = c.u64("summary_start");
    const auto summary_offset_start = c.u64("summary_offset_start");
    const auto crc = c.u32("summary_crc");
    if (summary_start != 0) {
      if (summary_start < kMagic.size() + kRecordHead || summary_start > at ||
          (summary_offset_start != 0 &&
           (summary_offset_start < summary_start || summary_offset_start > at)))
        throw ReadError(fmt::format(
            "{}: Footer at offset {}: summary_start {} / summary_offset_start {} outside the "
            "file's {} bytes before the footer",
            name_, at, summary_start, summary_offset_start, at));
      // Spec "Footer": the CRC covers the summary section through summary_offset_start.
      if (crc != 0) {
        const auto got = crc32_of(file_.subspan(summary_start, size - 8 - 4 - summary_start));
        if (got != crc)
          throw ReadError(
              fmt::format("{}: Footer at offset {}: summary CRC 0x{:08x}, the summary "
                          "section's bytes give 0x{:08x} (corrupt)",
                          name_, at, crc, got));
      }
      read_summary(summary_start, summary_offset_start == 0 ? at : summary_offset_start);
      indexed_ = true;
      return;
    }
  }
  scan();
}

void Reader::take_schema(Cursor& c) {
  Schema s;
  s.id = c.u16("id");
  s.name = c.str("name");
  s.encoding = c.str("encoding");
  const auto d = c.bytes32("data");
  s.data.assign(d.begin(), d.end());
  if (s.id == 0) c.fail("schema id 0 (reserved for \"no schema\")");
  if (!schemas_.count(s.id) && schemas_.size() >= limits_.max_records)
    c.fail("more schemas than the reader's limit");
  schemas_[s.id] = std::move(s);
}

void Reader::take_channel(Cursor& c) {
  Channel ch;
  ch.id = c.u16("id");
  ch.schema_id = c.u16("schema_id");
  ch.topic = c.str("topic");
  ch.message_encoding = c.str("message_encoding");
  ch.metadata = c.str_map("metadata");
  if (!channels_.count(ch.id) && channels_.size() >= limits_.max_records)
    c.fail("more channels than the reader's limit");
  channels_[ch.id] = std::move(ch);
}

namespace {

Metadata parse_metadata(Cursor& c) {
  Metadata m;
  m.name = c.str("name");
  m.entries = c.str_map("metadata");
  return m;
}

// Spec "Attachment": the CRC covers log_time through data.
Attachment parse_attachment(Cursor& c) {
  const auto begin = c.position();
  Attachment a;
  a.log_time = c.u64("log_time");
  a.create_time = c.u64("create_time");
  a.name = c.str("name");
  a.media_type = c.str("media_type");
  const auto d = c.bytes64("data");
  const auto covered = c.span_since(begin);
  const auto crc = c.u32("crc");
  if (crc != 0 && crc32_of(covered) != crc)
    c.fail(fmt::format("CRC 0x{:08x}, its bytes give 0x{:08x} (corrupt)", crc, crc32_of(covered)));
  a.data.assign(d.begin(), d.end());
  return a;
}

}  // namespace

// Spec "Summary Section": Schema, Channel, Chunk Index, Metadata Index, Attachment Index and
// Statistics records, in any order; others are skipped.
void Reader::read_summary(std::uint64_t begin, std::uint64_t end) {
  bool counted = false;
  std::vector<std::pair<std::uint64_t, bool>> indexed_records;  // (offset, is attachment)
  std::set<std::uint64_t> chunk_offsets;
  for (std::uint64_t pos = begin; pos < end;) {
    auto [op, c] = detail::record_at(file_.first(end), pos, name_, limits_);
    pos = c.record_end();
    switch (op) {
      case Op::kSchema:
        take_schema(c);
        break;
      case Op::kChannel:
        take_channel(c);
        break;
      case Op::kChunkIndex: {
        ChunkRef ref;
        ref.start = c.u64("message_start_time");
        ref.end = c.u64("message_end_time");
        ref.offset = c.u64("chunk_start_offset");
        const auto length = c.u64("chunk_length");
        if (ref.offset < kMagic.size() || ref.offset > begin || length > begin - ref.offset)
          c.fail(fmt::format("chunk [{}, +{}) is not inside the data section (before {})",
                             ref.offset, length, begin));
        if (!chunk_offsets.insert(ref.offset).second)
          c.fail(fmt::format("a second index of the chunk at offset {}", ref.offset));
        add_chunk(ref.offset, ref.start, ref.end);
        break;
      }
      case Op::kMetadataIndex:
      case Op::kAttachmentIndex: {
        const auto offset = c.u64("offset");
        const auto length = c.u64("length");
        if (offset < kMagic.size() || offset > begin || length > begin - offset)
          c.fail(fmt::format("record [{}, +{}) is not inside the data section (before {})", offset,
                             length, begin));
        if (indexed_records.size() >= limits_.max_records)
          c.fail("more metadata and attachments than the reader's limit");
        indexed_records.emplace_back(offset, op == Op::kAttachmentIndex);
        break;
      }
      case Op::kStatistics:
        message_count_ = c.u64("message_count");
        counted = true;
        break;
      default:
        break;  // Summary Offset, unknown opcodes
    }
  }
  for (const auto& [offset, attachment] : indexed_records) {
    auto [op, c] = detail::record_at(file_.first(begin), offset, name_, limits_);
    const auto want = attachment ? Op::kAttachment : Op::kMetadata;
    if (op != want)
      throw ReadError(fmt::format("{}: the {} index names offset {}, which holds opcode 0x{:02x}",
                                  name_, attachment ? "attachment" : "metadata", offset,
                                  static_cast<unsigned>(op)));
    if (attachment)
      attachments_.push_back(parse_attachment(c));
    else
      metadata_.push_back(parse_metadata(c));
  }
  // Spec "Data End": the record right before the summary, its CRC over every byte before it.
  const std::uint64_t data_end = begin - std::min<std::uint64_t>(begin, kRecordHead + 4);
  if (data_end >= kMagic.size() && file_[data_end] == Op::kDataEnd) {
    auto [op, c] = detail::record_at(file_.first(begin), data_end, name_, limits_);
    if (op == Op::kDataEnd && c.remaining() == 4 && c.record_end() == begin)
      check_data_crc(data_end, c.u32("data_crc"));
  }
  if (!counted) {  // no Statistics record: count the messages chunk by chunk
    for (const auto& ch : chunks_) index_chunk(ch.offset, /*take_records=*/false);
  }
}

void Reader::check_data_crc(std::uint64_t data_end_offset, std::uint32_t crc) const {
  if (crc == 0) return;  // spec "Data End": 0 = not computed
  const auto got = crc32_of(file_.first(data_end_offset));
  if (got != crc)
    throw ReadError(
        fmt::format("{}: Data End at offset {}: data section CRC 0x{:08x}, its bytes "
                    "give 0x{:08x} (corrupt)",
                    name_, data_end_offset, crc, got));
}

// Spec "Data Section": the records one after another from the Header on, until Data End,
// a Footer or the end of the file.
void Reader::scan() {
  std::uint64_t pos = kMagic.size();
  pos = detail::record_at(file_, pos, name_, limits_).second.record_end();  // the Header
  const std::uint64_t size = file_.size();
  while (pos < size) {
    if (!detail::record_fits(file_, pos, limits_, name_)) {
      truncated_at_ = pos;  // cut by the end of the file: not committed
      return;
    }
    auto [op, c] = detail::record_at(file_, pos, name_, limits_);
    const std::uint64_t at = pos;
    pos = c.record_end();
    switch (op) {
      case Op::kSchema:
        take_schema(c);
        break;
      case Op::kChannel:
        take_channel(c);
        break;
      case Op::kMessage:
        chunks_.push_back({at, 0, 0, /*loose_message=*/true});
        ++message_count_;
        break;
      case Op::kChunk: {
        add_chunk(at, 0, 0);
        index_chunk(at, /*take_records=*/true);
        break;
      }
      case Op::kMetadata:
        if (metadata_.size() >= limits_.max_records)
          c.fail("more metadata than the reader's limit");
        metadata_.push_back(parse_metadata(c));
        break;
      case Op::kAttachment:
        if (attachments_.size() >= limits_.max_records)
          c.fail("more attachments than the reader's limit");
        attachments_.push_back(parse_attachment(c));
        break;
      case Op::kDataEnd:
        check_data_crc(at, c.u32("data_crc"));
        return;
      case Op::kFooter:
        return;
      default:
        break;  // Message Index, Chunk Index, Statistics, unknown opcodes ...
    }
  }
}

// Spec "Chunk": the records, decompressed ("" or "zstd") to exactly uncompressed_size bytes and
// checked against uncompressed_crc when it is not 0.
std::vector<std::uint8_t> Reader::chunk_records(std::uint64_t offset) const {
  auto [op, c] = detail::record_at(file_, offset, name_, limits_);
  if (op != Op::kChunk)
    throw ReadError(fmt::format("{}: a chunk index names offset {}, which holds opcode 0x{:02x}",
                                name_, offset, static_cast<unsigned>(op)));
  c.u64("message_start_time");
  c.u64("message_end_time");
  const auto size = c.u64("uncompressed_size");
  const auto crc = c.u32("uncompressed_crc");
  const auto compression = c.str("compression");
  const auto packed = c.bytes64("records");
  if (size > limits_.max_chunk_uncompressed)
    c.fail(fmt::format("claims {} uncompressed bytes, above the reader's limit of {}", size,
                       limits_.max_chunk_uncompressed));
  std::vector<std::uint8_t> out;
  if (compression.empty()) {
    if (packed.size() != size)
      c.fail(fmt::format("uncompressed, {} record bytes but uncompressed_size {}", packed.size(),
                         size));
    out.assign(packed.begin(), packed.end());
  } else if (compression == "zstd") {
    out.resize(size);
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), packed.data(), packed.size());
    if (ZSTD_isError(n))
      c.fail(fmt::format("zstd: {} (uncompressed_size {})", ZSTD_getErrorName(n), size));
    if (n != size) c.fail(fmt::format("zstd gave {} bytes, uncompressed_size says {}", n, size));
  } else {
    c.fail(
        fmt::format("compression '{}' is not supported (this reader reads zstd and "
                    "uncompressed chunks)",
                    detail::printable(compression)));
  }
  if (crc != 0 && crc32_of(out) != crc)
    c.fail(fmt::format("uncompressed_crc 0x{:08x}, the records give 0x{:08x} (corrupt)", crc,
                       crc32_of(out)));
  return out;
}

// A chunk to read: its uncompressed_size counted against the limit of all chunks together.
void Reader::add_chunk(std::uint64_t offset, std::uint64_t start, std::uint64_t end) {
  auto [op, c] = detail::record_at(file_, offset, name_, limits_);
  if (op != Op::kChunk)
    throw ReadError(fmt::format("{}: a chunk index names offset {}, which holds opcode 0x{:02x}",
                                name_, offset, static_cast<unsigned>(op)));
  if (chunks_.size() >= limits_.max_records) c.fail("more chunks than the reader's limit");
  c.u64("message_start_time");
  c.u64("message_end_time");
  const auto size = c.u64("uncompressed_size");
  if (size > limits_.max_total_uncompressed - total_uncompressed_)
    c.fail(
        fmt::format("the chunks claim more than {} uncompressed bytes together, the reader's "
                    "limit",
                    limits_.max_total_uncompressed));
  total_uncompressed_ += size;
  chunks_.push_back({offset, start, end, false});
}

// The structure pass over one chunk: its Message records counted; in the scan (take_records)
// its Schema and Channel records taken too (spec "Chunk": they precede the messages using them).
void Reader::index_chunk(std::uint64_t offset, bool take_records) {
  const auto recs = chunk_records(offset);
  for (std::uint64_t pos = 0; pos < recs.size();) {
    auto [op, c] = detail::record_at(recs, pos, name_, limits_, offset);
    pos = c.record_end();
    if (op == Op::kMessage) {
      if (c.remaining() < 2 + 4 + 8 + 8) c.fail("shorter than its fixed fields");
      ++message_count_;
    } else if (take_records && op == Op::kSchema) {
      take_schema(c);
    } else if (take_records && op == Op::kChannel) {
      take_channel(c);
    }
  }
}

void Reader::for_each_message(const std::function<bool(const Message&)>& f, Order want) const {
  // File order: the chunks by offset. Log-time order (indexed): chunks by start time, each run
  // of chunks overlapping in time read together and its messages stably sorted by log_time.
  const bool by_time = indexed_ && want == Order::kLogTime;
  std::vector<ChunkRef> order = chunks_;
  std::stable_sort(order.begin(), order.end(), [&](const ChunkRef& a, const ChunkRef& b) {
    return by_time ? a.start < b.start : a.offset < b.offset;
  });
  std::vector<std::vector<std::uint8_t>> held;
  std::vector<Message> batch;
  std::uint64_t held_bytes = 0;
  auto add_message = [&](detail::Cursor& c) {
    Message m;  // spec "Message"
    m.channel_id = c.u16("channel_id");
    m.sequence = c.u32("sequence");
    m.log_time = c.u64("log_time");
    m.publish_time = c.u64("publish_time");
    m.data = c.rest();
    if (!channels_.count(m.channel_id))
      c.fail(fmt::format("message on channel {}, which no Channel record declares", m.channel_id));
    batch.push_back(m);
  };
  auto add_records = [&](std::span<const std::uint8_t> recs, std::uint64_t chunk_offset) {
    for (std::uint64_t pos = 0; pos < recs.size();) {
      auto [op, c] = detail::record_at(recs, pos, name_, limits_, chunk_offset);
      pos = c.record_end();
      if (op == Op::kMessage) add_message(c);
    }
  };
  auto emit = [&]() {
    if (by_time)
      std::stable_sort(batch.begin(), batch.end(),
                       [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
    for (const auto& m : batch)
      if (!f(m)) return false;
    batch.clear();
    held.clear();
    held_bytes = 0;
    return true;
  };
  std::uint64_t run_end = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto& ch = order[i];
    if (ch.loose_message) {
      auto c = detail::record_at(file_, ch.offset, name_, limits_).second;
      add_message(c);
    } else {
      held.push_back(chunk_records(ch.offset));
      held_bytes += held.back().size();
      if (held_bytes > limits_.max_overlap_bytes)
        throw ReadError(
            fmt::format("{}: chunks overlapping in time hold more than {} bytes "
                        "together (chunk at offset {})",
                        name_, limits_.max_overlap_bytes, ch.offset));
      add_records(held.back(), ch.offset);
      run_end = std::max(run_end, ch.end);
    }
    // Indexed: the run ends where the next chunk starts after every time seen so far.
    const bool run_over = !by_time || i + 1 == order.size() || order[i + 1].start > run_end;
    if (run_over && !emit()) return;
  }
}

}  // namespace bolter::mcap
