#pragma once
// The one checked decoder of serialized samples (XCDR1 with the 4-byte encapsulation header,
// either endianness) into the generated message classes. Every path that turns bytes from
// outside into a message takes it: both transport backends, the recorder (samples off the
// network) and the bag tools (samples out of a recording file). No DDS: library
// bolter::transport_cdr links bolter::msgs only.
//
// Before fastddsgen's deserializer sees the bytes, a walk over the IDL's reflection rejects a
// sequence longer than its bound or than the bytes left and any read past the end, allocating
// nothing (the generated code resizes a sequence to the length read off the wire first: one
// sample with a length of 2^32 - 1 made a reader allocate gigabytes; tests/fuzz, msgs_cdr).
#include <cstddef>
#include <span>
#include <vector>

#include <bolter/msgs.hpp>

namespace bolter::transport {

inline constexpr std::size_t kCdrEncapsulationSize = 4;  // 00 01 00 00: XCDR1, little endian

// True and `out` filled when `bytes` are a well-formed sample of T within its IDL bounds; false
// (out unspecified) otherwise. Never throws, never allocates for a length the bytes cannot hold.
template <msgs::Message T>
bool decode_cdr(std::span<const std::byte> bytes, T& out);

// Little-endian XCDR1 with zeroed padding (equal samples give equal bytes). Does not check the
// IDL bounds (the transport's writers do, before they encode).
template <msgs::Message T>
std::vector<std::byte> encode_cdr(const T& sample);

}  // namespace bolter::transport
