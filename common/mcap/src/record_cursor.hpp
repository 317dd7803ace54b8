#pragma once
// The reader's view of one record (spec "Serialization"): little-endian integers, uint32-length
// strings and maps, uint32/uint64-length byte arrays, every length checked against what is left
// of the record before it is used. A failure names the file, the record and its byte offset
// (for a record inside a chunk: its offset in the chunk's records and the chunk's offset).
#include <fmt/format.h>

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "bolter/mcap/reader.hpp"
#include "opcodes.hpp"

namespace bolter::mcap::detail {

inline const char* op_name(std::uint8_t op) {
  static constexpr const char* kNames[] = {
      "opcode 0x00",      "Header",     "Footer",        "Schema",         "Channel",
      "Message",          "Chunk",      "Message Index", "Chunk Index",    "Attachment",
      "Attachment Index", "Statistics", "Metadata",      "Metadata Index", "Summary Offset",
      "Data End"};
  return op < std::size(kNames) ? kNames[op] : "unknown-opcode";
}

// Text from the file for an error message: printable ASCII, at most 64 characters.
inline std::string printable(std::string_view s) {
  std::string out;
  for (char ch : s.substr(0, 64)) out += (ch >= 0x20 && ch < 0x7f) ? ch : '?';
  return out;
}

class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> whole, std::uint8_t op, std::uint64_t offset,
         const std::string& file, std::optional<std::uint64_t> chunk)
      : whole_(whole),
        d_(whole.subspan(9)),
        op_(op),
        offset_(offset),
        file_(&file),
        chunk_(chunk) {}

  std::uint8_t u8(const char* field) { return static_cast<std::uint8_t>(le(1, field)); }
  std::uint16_t u16(const char* field) { return static_cast<std::uint16_t>(le(2, field)); }
  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(le(4, field)); }
  std::uint64_t u64(const char* field) { return le(8, field); }
  // String: uint32 byte length, then the bytes.
  std::string str(const char* field) {
    const auto b = take(u32(field), field);
    return {reinterpret_cast<const char*>(b.data()), b.size()};
  }
  std::span<const std::uint8_t> bytes32(const char* field) { return take(u32(field), field); }
  std::span<const std::uint8_t> bytes64(const char* field) { return take(u64(field), field); }
  // Map<string, string>: uint32 byte length of the entries, then key, value, ...
  std::map<std::string, std::string> str_map(const char* field) {
    Cursor inner = *this;
    inner.d_ = take(u32(field), field);
    inner.pos_ = 0;
    std::map<std::string, std::string> m;
    while (inner.remaining() > 0) {
      auto k = inner.str(field);
      m[std::move(k)] = inner.str(field);
    }
    return m;
  }
  std::span<const std::uint8_t> rest() {
    const auto r = d_.subspan(pos_);
    pos_ = d_.size();
    return r;
  }
  std::uint64_t remaining() const { return d_.size() - pos_; }
  std::uint64_t position() const { return pos_; }
  std::span<const std::uint8_t> span_since(std::uint64_t p) const {
    return d_.subspan(p, pos_ - p);
  }
  std::span<const std::uint8_t> whole() const { return whole_; }
  // The offset just after this record in its container.
  std::uint64_t record_end() const { return offset_ + whole_.size(); }

  [[noreturn]] void fail(std::string_view what) const {
    if (chunk_)
      throw ReadError(
          fmt::format("{}: {} record at offset {} of the records of the Chunk at "
                      "offset {}: {}",
                      *file_, op_name(op_), offset_, *chunk_, what));
    throw ReadError(
        fmt::format("{}: {} record at offset {}: {}", *file_, op_name(op_), offset_, what));
  }

 private:
  std::uint64_t le(int n, const char* field) {
    if (remaining() < static_cast<std::uint64_t>(n))
      fail(fmt::format("field {} cut short ({} bytes needed, {} left in the record)", field, n,
                       remaining()));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t{d_[pos_ + i]} << (8 * i);
    pos_ += static_cast<std::uint64_t>(n);
    return v;
  }
  std::span<const std::uint8_t> take(std::uint64_t n, const char* field) {
    if (n > remaining())
      fail(fmt::format("field {} claims {} bytes, {} left in the record", field, n, remaining()));
    const auto r = d_.subspan(pos_, n);
    pos_ += n;
    return r;
  }

  std::span<const std::uint8_t> whole_;  // opcode, length, content
  std::span<const std::uint8_t> d_;      // content
  std::uint64_t pos_ = 0;
  std::uint8_t op_;
  std::uint64_t offset_;
  const std::string* file_;
  std::optional<std::uint64_t> chunk_;
};

inline std::uint64_t length_at(std::span<const std::uint8_t> c, std::uint64_t pos) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{c[pos + 1 + i]} << (8 * i);
  return v;
}

// The record at `pos` of `container` (the file, or a chunk's records); a record that does not
// fit in what is left of the container is an error.
inline std::pair<Op, Cursor> record_at(std::span<const std::uint8_t> container, std::uint64_t pos,
                                       const std::string& file, const ReaderLimits&,
                                       std::optional<std::uint64_t> chunk = std::nullopt) {
  const auto where = [&] {
    return chunk ? fmt::format("offset {} of the records of the Chunk at offset {}", pos, *chunk)
                 : fmt::format("offset {}", pos);
  };
  if (pos > container.size() || container.size() - pos < 9)
    throw ReadError(
        fmt::format("{}: truncated: a record at {} is cut by the end ({} bytes left, "
                    "opcode and length need 9)",
                    file, where(), pos > container.size() ? 0 : container.size() - pos));
  const auto op = container[pos];
  const auto length = length_at(container, pos);
  const auto left = container.size() - pos - 9;
  if (length > left)
    throw ReadError(
        fmt::format("{}: {} record at {} claims {} bytes, {} are left (truncated, or "
                    "a corrupt length)",
                    file, op_name(op), where(), length, left));
  return {static_cast<Op>(op), Cursor(container.subspan(pos, 9 + length), op, pos, file, chunk)};
}

// For the scan: false if the record at `pos` is cut by the end of the file with a length a
// record of a committed file can have (the writer died in it); a larger claim is an error.
inline bool record_fits(std::span<const std::uint8_t> file, std::uint64_t pos,
                        const ReaderLimits& limits, const std::string& name) {
  if (file.size() - pos < 9) return false;
  const auto length = length_at(file, pos);
  if (length <= file.size() - pos - 9) return true;
  // A chunk's records compress to at most a little more than their size (zstd's bound).
  const std::uint64_t plausible =
      limits.max_chunk_uncompressed + (limits.max_chunk_uncompressed >> 7) + 4096;
  if (length > plausible)
    throw ReadError(
        fmt::format("{}: {} record at offset {} claims {} bytes: more than the {} "
                    "left in the file and than any record this reader accepts ({})",
                    name, op_name(file[pos]), pos, length, file.size() - pos - 9, plausible));
  return false;
}

}  // namespace bolter::mcap::detail
