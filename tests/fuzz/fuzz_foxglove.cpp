// A Foxglove WebSocket client's frames as the bridge's session judges them: the input is split
// at NUL bytes into frames, each sent as text (first byte even) or binary (odd), into one
// session. Every frame is accepted or answered with one error Status that is valid JSON, and a
// refused frame changes neither the subscriptions nor the client channels; the limits hold.
#include <bolter/foxglove/session.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_check.hpp"

namespace fg = bolter::foxglove;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fg::SessionLimits limits;
  limits.max_subscriptions = 4;
  limits.max_client_channels = 2;
  limits.max_text_bytes = 4096;
  limits.max_binary_bytes = 4096;
  std::vector<fg::ServerChannel> channels;
  for (std::uint32_t id = 0; id < 6; ++id)
    channels.push_back({id, "t" + std::to_string(id), "T", ""});
  fg::ClientSession s(channels, {"bolter/goal", "bolter/emergency_stop"}, limits);

  std::size_t pos = 0;
  std::uint64_t now = 0;
  while (pos < size) {
    std::size_t end = pos;
    while (end < size && data[end] != 0) ++end;
    if (end > pos) {
      const bool text = data[pos] % 2 == 0;
      const std::span<const std::uint8_t> frame(data + pos + 1, end - pos - 1);
      const auto subs = s.subscription_count(), clients = s.client_channel_count();
      std::vector<std::string> replies;
      if (text) {
        replies = s.on_text({reinterpret_cast<const char*>(frame.data()), frame.size()});
      } else {
        auto r = s.on_binary(frame);
        if (auto* e = std::get_if<std::string>(&r))
          replies.push_back(*e);
        else if (std::get<fg::ClientSession::Publish>(r).topic != "bolter/goal" &&
                 std::get<fg::ClientSession::Publish>(r).topic != "bolter/emergency_stop")
          bolter::fuzz::fail("foxglove", "a publish on a topic clients may not write");
      }
      if (replies.size() > 1) bolter::fuzz::fail("foxglove", "more than one reply to a frame");
      if (!replies.empty()) {
        const auto j = nlohmann::json::parse(replies[0], nullptr, false);
        if (j.is_discarded() || j.value("op", "") != "status" || j.value("level", -1) != 2)
          bolter::fuzz::fail("foxglove", "a refusal that is not an error Status");
        if (s.subscription_count() != subs || s.client_channel_count() != clients)
          bolter::fuzz::fail("foxglove", "a refused frame changed the session");
      }
      if (s.subscription_count() > limits.max_subscriptions ||
          s.client_channel_count() > limits.max_client_channels)
        bolter::fuzz::fail("foxglove", "over a limit");
      for (std::uint32_t c = 0; c < 6; ++c) (void)s.admit(c, now);
      now += 7'000'000;
    }
    pos = end + 1;
  }
  return 0;
}
