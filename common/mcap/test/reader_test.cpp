// The MCAP reader: files of the project's Writer read back (both compressions, with and without
// a summary), and files built here byte by byte after the specification's record tables
// (unknown opcodes, lz4, hostile lengths), independent of the writer.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>
#include <vector>

#include "bolter/mcap/reader.hpp"
#include "bolter/mcap/writer.hpp"
#include "bolter/testing/temp_dir.hpp"

namespace bm = bolter::mcap;
namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A file in this process's own directory, removed with it when the process ends (ctest runs
// each case, each compression of a parameterised one, in its own process, in parallel).
fs::path temp(const std::string& name) {
  static const bolter::testing::TempDir dir("bolter-mcap-reader-test");
  return dir.path / name;
}

void put(Bytes& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_str(Bytes& b, const std::string& s) {
  put(b, s.size(), 4);
  b.insert(b.end(), s.begin(), s.end());
}
// A record after spec "Records": opcode, uint64 length, content.
Bytes record(std::uint8_t op, const Bytes& content) {
  Bytes r{op};
  put(r, content.size(), 8);
  r.insert(r.end(), content.begin(), content.end());
  return r;
}
Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}
const Bytes kMagic{0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
Bytes header() {
  Bytes c;
  put_str(c, "");
  put_str(c, "test");
  return record(0x01, c);
}
Bytes schema(std::uint16_t id) {
  Bytes c;
  put(c, id, 2);
  put_str(c, "T");
  put_str(c, "omgidl");
  put_str(c, "struct T {};");
  return record(0x03, c);
}
Bytes channel(std::uint16_t id, std::uint16_t schema_id, const std::string& topic) {
  Bytes c;
  put(c, id, 2);
  put(c, schema_id, 2);
  put_str(c, topic);
  put_str(c, "cdr");
  put(c, 0, 4);  // empty metadata map
  return record(0x04, c);
}
Bytes message(std::uint16_t ch, std::uint32_t seq, std::uint64_t t, const Bytes& data) {
  Bytes c;
  put(c, ch, 2);
  put(c, seq, 4);
  put(c, t, 8);
  put(c, t + 1, 8);
  c.insert(c.end(), data.begin(), data.end());
  return record(0x05, c);
}
// An uncompressed Chunk with uncompressed_crc 0 ("not computed") unless given.
Bytes chunk(const Bytes& records, const std::string& compression = "",
            std::uint64_t uncompressed_size = ~std::uint64_t{0}) {
  Bytes c;
  put(c, 0, 8);
  put(c, 0, 8);
  put(c, uncompressed_size == ~std::uint64_t{0} ? records.size() : uncompressed_size, 8);
  put(c, 0, 4);
  put_str(c, compression);
  put(c, records.size(), 8);
  c.insert(c.end(), records.begin(), records.end());
  return record(0x06, c);
}

struct Written {
  std::uint16_t channel;
  std::uint32_t seq;
  std::uint64_t log_time;
  Bytes data;
};

// 600 messages on three channels of two schemas; log times jump back and forth (i * 7919 mod
// 1000 is a permutation of 0..999 since 7919 is prime to 1000) so that chunks overlap in time.
std::vector<Written> sample_messages() {
  std::vector<Written> out;
  for (std::uint32_t i = 0; i < 600; ++i)
    out.push_back({static_cast<std::uint16_t>(i % 3), i, 1000 + (i * 7919u) % 1000u,
                   Bytes(1 + i % 40, static_cast<std::uint8_t>(i))});
  return out;
}

void write_file(const fs::path& path, bm::Compression compression, std::size_t stop_after = 0,
                std::uintmax_t* flushed_size = nullptr) {
  bm::WriterOptions o;
  o.library = "reader test";
  o.compression = compression;
  o.chunk_size = 2048;
  bm::Writer w(path, o);
  const auto a = w.add_schema("A", "omgidl", "struct A {};");
  const auto b = w.add_schema("B", "omgidl", "struct B {};");
  w.add_channel(a, "t/a", "cdr", {{"qos", "reliable"}});
  w.add_channel(b, "t/b", "cdr");
  w.add_channel(a, "t/c", "cdr", {{"writer_guid", "01"}});
  w.write_metadata("bolter.run.start", {{"mode", "lockstep"}});
  std::size_t n = 0;
  for (const auto& m : sample_messages()) {
    w.write_message(m.channel, m.seq, m.log_time, m.log_time + 1, m.data);
    if (++n == stop_after) {
      w.flush();  // what a killed recorder leaves: the flushed chunks, no summary
      if (flushed_size) *flushed_size = fs::file_size(path);
      fs::copy_file(path, fs::path(path) += ".flushed", fs::copy_options::overwrite_existing);
    }
  }
  w.write_metadata("bolter.run", {{"mode", "lockstep"}, {"complete", "1"}});
  w.close();
}

std::vector<Written> read_all(const bm::Reader& r, bm::Reader::Order order) {
  std::vector<Written> out;
  r.for_each_message(
      [&](const bm::Message& m) {
        EXPECT_EQ(m.publish_time, m.log_time + 1);
        out.push_back({m.channel_id, m.sequence, m.log_time, Bytes(m.data.begin(), m.data.end())});
        return true;
      },
      order);
  return out;
}

bool same(const std::vector<Written>& a, const std::vector<Written>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tie(a[i].channel, a[i].seq, a[i].log_time, a[i].data) !=
        std::tie(b[i].channel, b[i].seq, b[i].log_time, b[i].data))
      return false;
  return true;
}

std::string error_of(const Bytes& file) {
  try {
    bm::Reader r(file, "f.mcap");
    r.for_each_message([](const bm::Message&) { return true; });
  } catch (const bm::ReadError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

class McapRoundTrip : public ::testing::TestWithParam<bm::Compression> {};

TEST_P(McapRoundTrip, WritersFileReadsBackInFileAndLogTimeOrder) {
  const auto path = temp("roundtrip.mcap");
  write_file(path, GetParam());
  const bm::Reader r(path);
  EXPECT_TRUE(r.indexed());
  EXPECT_EQ(r.library(), "reader test");
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schemas().at(2).name, "B");
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channels().at(0).metadata.at("qos"), "reliable");
  EXPECT_EQ(r.channels().at(2).schema_id, 1u);
  ASSERT_EQ(r.metadata().size(), 2u);
  EXPECT_EQ(r.metadata()[1].entries.at("complete"), "1");
  EXPECT_EQ(r.message_count(), 600u);
  const auto written = sample_messages();
  EXPECT_TRUE(same(read_all(r, bm::Reader::Order::kFile), written));
  // Log-time order: the written list stably sorted by log time (ties keep the written order).
  auto by_time = written;
  std::stable_sort(by_time.begin(), by_time.end(),
                   [](const Written& a, const Written& b) { return a.log_time < b.log_time; });
  EXPECT_TRUE(same(read_all(r, bm::Reader::Order::kLogTime), by_time));
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(bm::Compression::kZstd, bm::Compression::kNone),
                         [](const ::testing::TestParamInfo<bm::Compression>& p) {
                           return p.param == bm::Compression::kZstd ? "zstd" : "none";
                         });

TEST(McapReader, FileWithoutSummaryIsScannedUpToItsLastFlush) {
  const auto path = temp("killed.mcap");
  std::uintmax_t flushed = 0;
  write_file(path, bm::Compression::kZstd, 300, &flushed);
  const auto written = sample_messages();
  const std::vector<Written> first300(written.begin(), written.begin() + 300);
  {  // The bytes a killed writer leaves after its flush: 300 messages, in file order.
    const bm::Reader r(fs::path(path) += ".flushed");
    EXPECT_FALSE(r.indexed());
    EXPECT_FALSE(r.truncated_at());
    EXPECT_EQ(r.message_count(), 300u);
    EXPECT_EQ(r.channels().size(), 3u);
    ASSERT_EQ(r.metadata().size(), 1u);
    EXPECT_EQ(r.metadata()[0].name, "bolter.run.start");
    EXPECT_TRUE(same(read_all(r, bm::Reader::Order::kLogTime), first300));
  }
  {  // Died inside the next chunk: 40 bytes of it; the scan stops where it starts.
    Bytes cut = slurp(path);
    cut.resize(flushed + 40);
    const bm::Reader r(cut, "cut.mcap");
    EXPECT_EQ(r.truncated_at(), flushed);
    EXPECT_TRUE(same(read_all(r, bm::Reader::Order::kFile), first300));
  }
}

TEST(McapReader, CorruptedBytesFailTheirCrc) {
  const auto path = temp("crc.mcap");
  write_file(path, bm::Compression::kNone, 300);
  Bytes full = slurp(path);
  Bytes flushed = slurp(fs::path(path) += ".flushed");
  // Byte 200 lies inside the first chunk's records: magic 8 + Header 28 (9 + 4 + 0 + 4 + 11
  // "reader test") + Metadata 53 (9 + 4+16 + 4 + 4+4 + 4+8) put the Chunk at 89, its records at
  // 89 + 49 (9 + 8+8+8+4 + 4 + 8) = 138, and the chunk holds 2048 bytes of them.
  const std::size_t at = 200;
  full[at] ^= 0x40;
  flushed[at] ^= 0x40;
  // With a summary, Data End's CRC covers every byte of the data section.
  EXPECT_NE(error_of(full).find("data section CRC"), std::string::npos) << error_of(full);
  // Without, the chunk's own uncompressed_crc catches it.
  EXPECT_NE(error_of(flushed).find("uncompressed_crc"), std::string::npos) << error_of(flushed);
}

TEST(McapReader, TruncatedFilesAreRefusedByName) {
  EXPECT_NE(error_of(Bytes(kMagic.begin(), kMagic.begin() + 5)).find("not an MCAP file"),
            std::string::npos);
  const Bytes h = cat({kMagic, header()});
  // Cut inside the Header: the record claims more bytes than remain.
  const Bytes cut(h.begin(), h.end() - 3);
  const auto e = error_of(cut);
  EXPECT_NE(e.find("Header record at offset 8"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

TEST(McapReader, OversizedLengthsAreRefused) {
  // A Schema record whose length field claims 2^62 bytes: beyond the file and any limit.
  Bytes f = cat({kMagic, header(), schema(1)});
  const std::size_t len_at = kMagic.size() + header().size() + 1;
  for (int i = 0; i < 8; ++i)
    f[len_at + i] = static_cast<std::uint8_t>((std::uint64_t{1} << 62) >> (8 * i));
  auto e = error_of(f);
  EXPECT_NE(e.find("Schema record at offset"), std::string::npos) << e;
  EXPECT_NE(e.find("4611686018427387904"), std::string::npos) << e;  // 2^62
  // A chunk claiming 10 GB uncompressed is refused before anything is allocated.
  const Bytes big = cat({kMagic, header(), chunk(Bytes(16, 0), "zstd", 10'000'000'000)});
  e = error_of(big);
  EXPECT_NE(e.find("claims 10000000000 uncompressed bytes"), std::string::npos) << e;
  // A string inside a record claiming more than the record holds.
  Bytes s = cat({kMagic, header(), schema(1)});
  s[kMagic.size() + header().size() + 9 + 2] = 0xFF;  // low byte of the name's length
  e = error_of(s);
  EXPECT_NE(e.find("field name claims"), std::string::npos) << e;
}

TEST(McapReader, UnknownOpcodesAreSkippedAndLz4IsRefusedByName) {
  // Spec "Records": unknown opcodes (0x80 and up are private) are skipped, at the top level
  // and inside chunks. Expected: exactly the one message, its fields as built.
  const Bytes recs = cat({schema(1), channel(4, 1, "x"), record(0x81, Bytes(7, 1)),
                          message(4, 9, 123, Bytes{1, 2, 3})});
  const Bytes f = cat({kMagic, header(), record(0x80, Bytes(5, 0)), chunk(recs), record(0xF0, {}),
                       record(0x0F, Bytes(4, 0))});
  const bm::Reader r(f, "u.mcap");
  EXPECT_FALSE(r.indexed());
  ASSERT_EQ(r.message_count(), 1u);
  const auto all = read_all(r, bm::Reader::Order::kFile);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].channel, 4u);
  EXPECT_EQ(all[0].seq, 9u);
  EXPECT_EQ(all[0].log_time, 123u);
  EXPECT_EQ(all[0].data, (Bytes{1, 2, 3}));
  EXPECT_EQ(r.channels().at(4).topic, "x");

  const auto e = error_of(cat({kMagic, header(), chunk(recs, "lz4")}));
  EXPECT_NE(e.find("compression 'lz4' is not supported"), std::string::npos) << e;
  // The chunk follows the magic and the Header record.
  const auto chunk_at = std::to_string(kMagic.size() + header().size());
  EXPECT_NE(e.find("Chunk record at offset " + chunk_at), std::string::npos) << e;
}

TEST(McapReader, MessageOnAnUndeclaredChannelIsAnError) {
  const Bytes f = cat({kMagic, header(), chunk(message(7, 1, 5, Bytes{1}))});
  EXPECT_NE(error_of(f).find("channel 7"), std::string::npos) << error_of(f);
}

TEST(McapReader, ChunksClaimingMoreThanTheTotalLimitTogetherAreRefused) {
  // Two uncompressed chunks of one Message record each: 9 + 22 + 40 = 71 bytes of records
  // apiece, 142 together. A total limit of 100 takes the first and refuses the second.
  const Bytes recs = cat({schema(1), channel(1, 1, "x")});
  const Bytes m = message(1, 1, 1, Bytes(40, 7));
  ASSERT_EQ(m.size(), 71u);
  const Bytes f = cat({kMagic, header(), recs, chunk(m), chunk(m)});
  bm::ReaderLimits limits;
  limits.max_total_uncompressed = 100;
  std::string e = "no error";
  try {
    bm::Reader r(f, "two.mcap", limits);
  } catch (const bm::ReadError& err) {
    e = err.what();
  }
  EXPECT_NE(e.find("more than 100 uncompressed bytes together"), std::string::npos) << e;
  limits.max_total_uncompressed = 142;  // exactly both
  EXPECT_EQ(bm::Reader(f, "two.mcap", limits).message_count(), 2u);
}

TEST(McapReader, MessagesOutsideChunksAreReadInFileOrderAndNamedByTheirFileOffset) {
  // Spec "Use of chunk records": Schema, Channel and Message records may stand in the data
  // section itself. A loose message, then a chunked one: both, in that order.
  const Bytes defs = cat({kMagic, header(), schema(1), channel(2, 1, "x")});
  const Bytes f = cat({defs, message(2, 1, 50, Bytes{9}), chunk(message(2, 2, 10, Bytes{8}))});
  const bm::Reader r(f, "loose.mcap");
  ASSERT_EQ(r.message_count(), 2u);
  const auto all = read_all(r, bm::Reader::Order::kLogTime);  // scanned: file order
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].seq, 1u);
  EXPECT_EQ(all[1].seq, 2u);
  // A loose message on an undeclared channel: its own offset in the file (right after defs).
  const Bytes bad = cat({defs, message(5, 1, 50, Bytes{9})});
  const auto e = error_of(bad);
  EXPECT_NE(e.find("Message record at offset " + std::to_string(defs.size()) +
                   ": message on "
                   "channel 5"),
            std::string::npos)
      << e;
}
