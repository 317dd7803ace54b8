// An MCAP file from anywhere through bolter::mcap::Reader: its structure (magic, footer and
// summary or the scan of the data section), then every message in both orders. Every input is
// read or refused with a ReadError that says what is wrong; the small limits below must hold
// (a chunk claiming more is refused before its buffer exists, and so are chunks claiming more
// than 16 MiB together); every message yielded names a
// declared channel; a scanned file yields exactly the messages its structure pass counted.
#include <bolter/mcap/reader.hpp>
#include <cstdint>
#include <vector>

#include "fuzz_check.hpp"

namespace bm = bolter::mcap;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bm::ReaderLimits limits;
  limits.max_chunk_uncompressed = std::uint64_t{1} << 20;
  limits.max_overlap_bytes = std::uint64_t{4} << 20;
  limits.max_records = 4096;
  limits.max_total_uncompressed = std::uint64_t{16} << 20;
  try {
    const bm::Reader r(std::vector<std::uint8_t>(data, data + size), "fuzz.mcap", limits);
    if (r.schemas().size() > limits.max_records || r.channels().size() > limits.max_records)
      bolter::fuzz::fail("mcap_reader", "more schemas or channels than the limit");
    for (const auto order : {bm::Reader::Order::kFile, bm::Reader::Order::kLogTime}) {
      std::uint64_t n = 0;
      r.for_each_message(
          [&](const bm::Message& m) {
            if (!r.channels().count(m.channel_id))
              bolter::fuzz::fail("mcap_reader", "a message on an undeclared channel");
            ++n;
            return true;
          },
          order);
      if (!r.indexed() && n != r.message_count())
        bolter::fuzz::fail("mcap_reader",
                           "the scan yielded another number of messages than it counted");
    }
  } catch (const bm::ReadError& e) {
    bolter::fuzz::expect_message("mcap_reader", e);
  }
  return 0;
}
