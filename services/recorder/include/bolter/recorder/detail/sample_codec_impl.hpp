// Internal: template definitions of sample_codec.hpp.
#pragma once

#include <bolter/transport/cdr.hpp>

namespace bolter::recorder {

// The transport's checked decoder: samples off the network and out of a recording file are
// decoded exactly as the transport's readers decode them.
template <msgs::Message T>
bool decode(std::span<const std::byte> cdr, T& out) {
  return transport::decode_cdr(cdr, out);
}

template <msgs::Message T>
std::vector<std::byte> encode(const T& sample) {
  return transport::encode_cdr(sample);
}

}  // namespace bolter::recorder
