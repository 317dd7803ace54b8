// The MCAP writer's byte layout checked against the specification's record tables, read back
// here by offsets computed from those tables (not by the writer's code). The independent reader
// test is tests/mcap (npm's @mcap/core).
#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bolter/mcap/writer.hpp"
#include "bolter/testing/temp_dir.hpp"

namespace bm = bolter::mcap;
namespace fs = std::filesystem;

namespace {

std::vector<std::uint8_t> slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::uint64_t le(const std::vector<std::uint8_t>& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t{b.at(at + i)} << (8 * i);
  return v;
}

std::uint32_t crc(const std::uint8_t* d, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(0, d, static_cast<uInt>(n)));
}

const std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

bm::WriterOptions options(const std::string& library,
                          bm::Compression compression = bm::Compression::kZstd,
                          std::size_t chunk_size = std::size_t{1} << 20) {
  bm::WriterOptions o;
  o.library = library;
  o.compression = compression;
  o.chunk_size = chunk_size;
  return o;
}

// A file in this process's own directory, removed with it when the process ends (ctest runs
// each case, each compression of a parameterised one, in its own process, in parallel).
fs::path temp(const std::string& name) {
  static const bolter::testing::TempDir dir("bolter-mcap-writer-test");
  return dir.path / name;
}

}  // namespace

TEST(McapWriter, EmptyFileHasTheSpecsLayoutAndLength) {
  const auto path = temp("empty.mcap");
  bm::Writer(path, options("lib")).close();
  const auto b = slurp(path);
  // Sizes from the spec's tables (record = 1 opcode + 8 length + content):
  //   magic 8; Header: profile "" (4) + library "lib" (4 + 3) = 11 -> 20;
  //   DataEnd: crc 4 -> 13; Statistics: 8+2+4+4+4+4+8+8 + map 4 = 46 -> 55;
  //   SummaryOffset: 1 + 8 + 8 = 17 -> 26; Footer: 8 + 8 + 4 = 20 -> 29; magic 8.
  ASSERT_EQ(b.size(), 8u + 20 + 13 + 55 + 26 + 29 + 8);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), b.begin()));
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), b.end() - 8));
  EXPECT_EQ(b[8], 0x01);  // Header
  const std::size_t data_end = 8 + 20;
  EXPECT_EQ(b[data_end], 0x0F);
  EXPECT_EQ(le(b, data_end + 9, 4), crc(b.data(), data_end));  // CRC of all bytes before it
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], 0x02);
  const auto summary_start = le(b, footer + 9, 8);
  const auto summary_offset_start = le(b, footer + 17, 8);
  EXPECT_EQ(summary_start, data_end + 13);
  EXPECT_EQ(b[summary_start], 0x0B);  // Statistics, the only summary record
  EXPECT_EQ(summary_offset_start, summary_start + 55);
  EXPECT_EQ(b[summary_offset_start], 0x0E);
  EXPECT_EQ(b[summary_offset_start + 9], 0x0B);  // its group's opcode
  EXPECT_EQ(le(b, summary_offset_start + 10, 8), summary_start);
  EXPECT_EQ(le(b, summary_offset_start + 18, 8), 55u);
  // Footer CRC: summary start through the summary_offset_start field.
  EXPECT_EQ(le(b, footer + 25, 4), crc(b.data() + summary_start, footer + 25 - summary_start));
}

TEST(McapWriter, ChunkDecompressesToItsRecordsWithTheStatedSizeAndCrc) {
  const auto path = temp("chunk.mcap");
  const std::vector<std::uint8_t> payload{0, 1, 0, 0, 42, 43, 44, 45};  // 8 bytes of "CDR"
  {
    bm::Writer w(path, options("t"));
    const auto s = w.add_schema("m::T", "omgidl", "module m { struct T { long x; }; };");
    const auto c = w.add_channel(s, "topic/a", "cdr");
    w.write_message(c, 7, 1000, 900, payload);
    w.write_message(c, 8, 2000, 1900, payload);
    w.close();
    EXPECT_EQ(w.statistics().message_count, 2u);
    EXPECT_EQ(w.statistics().chunk_count, 1u);
  }
  const auto b = slurp(path);
  const std::size_t chunk = 8 + 1 + 8 + 4 + 4 + 1;  // after magic and Header (library "t")
  ASSERT_EQ(b[chunk], 0x06);
  const std::size_t c = chunk + 9;
  EXPECT_EQ(le(b, c, 8), 1000u);  // message_start_time
  EXPECT_EQ(le(b, c + 8, 8), 2000u);
  const auto uncompressed = le(b, c + 16, 8);
  const auto records_crc = le(b, c + 24, 4);
  ASSERT_EQ(le(b, c + 28, 4), 4u);  // compression "zstd"
  EXPECT_EQ(std::string(b.begin() + c + 32, b.begin() + c + 36), "zstd");
  const auto packed = le(b, c + 36, 8);
  std::vector<std::uint8_t> out(uncompressed);
  ASSERT_EQ(ZSTD_decompress(out.data(), out.size(), b.data() + c + 44, packed), uncompressed);
  EXPECT_EQ(crc(out.data(), out.size()), records_crc);
  // Inside: Schema, Channel, then two Messages (each 9 + 2+4+8+8 + 8 = 39 bytes) at the end.
  EXPECT_EQ(out[0], 0x03);
  const std::size_t second = out.size() - 39;
  ASSERT_EQ(out[second], 0x05);
  EXPECT_EQ(le(out, second + 11, 4), 8u);     // sequence
  EXPECT_EQ(le(out, second + 15, 8), 2000u);  // log_time
  EXPECT_EQ(le(out, second + 23, 8), 1900u);  // publish_time
  EXPECT_EQ(out[second + 31 + 4], 42);        // payload after the 4-byte CDR header
  ASSERT_EQ(out[second - 39], 0x05);
}

TEST(McapWriter, UncompressedChunksKeepTheirRecordsVerbatim) {
  const auto path = temp("plain.mcap");
  const std::vector<std::uint8_t> payload(100, 0xAB);
  bm::Writer w(path, options("", bm::Compression::kNone, 150));
  const auto raw = w.add_channel(0, "raw", "application/octet-stream");
  for (int i = 0; i < 5; ++i) w.write_message(raw, i, i, i, payload);
  w.close();
  // 100-byte payloads make 131-byte Message records; the first chunk also holds the Channel
  // record, so each closes after one or two messages: at least 3 chunks for 5 messages.
  EXPECT_GE(w.statistics().chunk_count, 3u);
  const auto b = slurp(path);
  const std::size_t c = 8 + 17 + 9;
  EXPECT_EQ(le(b, c + 28, 4), 0u);                // compression ""
  EXPECT_EQ(le(b, c + 32, 8), le(b, c + 16, 8));  // records length == uncompressed_size
}

TEST(McapWriter, RefusesUnknownIdsAndCallsAfterClose) {
  const auto path = temp("bad.mcap");
  bm::Writer w(path);
  EXPECT_THROW(w.add_channel(3, "t", "cdr"), bm::WriteError);  // schema 3 never added
  const std::vector<std::uint8_t> d{1};
  EXPECT_THROW(w.write_message(0, 0, 0, 0, d), bm::WriteError);  // no channel yet
  const auto c = w.add_channel(0, "t", "json");
  w.write_message(c, 0, 0, 0, d);
  w.close();
  try {
    w.write_message(c, 0, 0, 0, d);
    FAIL() << "write after close accepted";
  } catch (const bm::WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("after close()"), std::string::npos) << e.what();
  }
}

TEST(McapWriter, UnwritableFileIsNamedInTheError) {
  try {
    bm::Writer w("/nonexistent-dir/x.mcap");
    FAIL() << "opened a file in a missing folder";
  } catch (const bm::WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.mcap"), std::string::npos);
  }
}
