#include "outbox_stream.hpp"

namespace bolter::bridge {

void append_frame(std::vector<std::uint8_t>& out, Opcode opcode,
                  std::span<const std::uint8_t> payload) {
  const std::uint64_t n = payload.size();
  out.push_back(static_cast<std::uint8_t>(0x80 | static_cast<std::uint8_t>(opcode)));  // FIN
  int length_bytes = 0;  // the extended payload length after the second byte
  if (n <= 125) {
    out.push_back(static_cast<std::uint8_t>(n));  // MASK bit 0: a server never masks
  } else if (n <= 0xffff) {
    out.push_back(126);
    length_bytes = 2;
  } else {
    out.push_back(127);
    length_bytes = 8;
  }
  for (int i = length_bytes - 1; i >= 0; --i)
    out.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
  out.insert(out.end(), payload.begin(), payload.end());
}

}  // namespace bolter::bridge
