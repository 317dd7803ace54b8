// The bridge's WebSocket server against a client it does not share code with: Beast's client
// role reads every frame (the server frames its data itself, outbox_stream.hpp), answers or
// sends the control frames (ping, close) and checks their framing as RFC 6455 asks. Runs in a
// private network namespace (CMakeLists.txt): the server listens on loopback.
#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "ws_server.hpp"

namespace bolter::bridge {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using namespace std::chrono_literals;

constexpr std::uint32_t kChannel = 7;
constexpr std::uint32_t kSubscription = 3;

ServerOptions options(std::chrono::nanoseconds flush_period) {
  ServerOptions o;
  o.port = 0;
  o.channels = {{.id = kChannel,
                 .topic = "bolter/joint_state",
                 .schema_name = "bolter::msg::JointState",
                 .schema = "struct JointState {};"}};
  o.limits.max_rate_hz = 0;  // every sample: the test counts them
  o.max_queued_frames = 1024;
  o.flush_period = flush_period;
  return o;
}

std::vector<std::byte> payload(std::size_t n) {
  std::vector<std::byte> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::byte>((i * 7 + n) & 0xff);
  return p;
}

// A Beast client connected to `server`, past its greeting (Server Info and Advertise), and
// subscribed to kChannel once the server says so.
struct Client {
  asio::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  std::vector<std::string> pongs;

  explicit Client(Server& server) {
    ws.next_layer().connect({asio::ip::make_address("127.0.0.1"), server.port()});
    ws.set_option(websocket::stream_base::decorator([](websocket::request_type& r) {
      r.set(beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1");
    }));
    ws.read_message_max(1 << 22);
    ws.control_callback([this](websocket::frame_type kind, beast::string_view body) {
      if (kind == websocket::frame_type::pong) pongs.emplace_back(body);
    });
    ws.handshake("127.0.0.1", "/");
    for (int texts = 0; texts < 2; ++texts) {  // Server Info, Advertise
      beast::flat_buffer b;
      ws.read(b);
      EXPECT_TRUE(ws.got_text());
    }
    ws.text(true);
    ws.write(asio::buffer(
        std::string(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":7}]})")));
    for (auto end = std::chrono::steady_clock::now() + 5s; server.subscribed_channels().empty();) {
      if (std::chrono::steady_clock::now() > end) {
        ADD_FAILURE() << "the subscription never took";
        return;
      }
      std::this_thread::sleep_for(2ms);
    }
  }

  // The next binary message: opcode, subscription id, time stamp, payload (little-endian).
  struct Message {
    std::uint8_t opcode = 0;
    std::uint32_t subscription = 0;
    std::uint64_t time_ns = 0;
    std::vector<std::byte> payload;
  };
  Message read_message() {
    beast::flat_buffer b;
    ws.read(b);
    EXPECT_FALSE(ws.got_text());
    const auto* p = static_cast<const std::uint8_t*>(b.cdata().data());
    Message m;
    EXPECT_GE(b.size(), 13u);
    if (b.size() < 13) return m;
    m.opcode = p[0];
    for (int i = 0; i < 4; ++i) m.subscription |= std::uint32_t{p[1 + i]} << (8 * i);
    for (int i = 0; i < 8; ++i) m.time_ns |= std::uint64_t{p[5 + i]} << (8 * i);
    const auto* data = reinterpret_cast<const std::byte*>(p + 13);
    m.payload.assign(data, data + (b.size() - 13));
    return m;
  }
};

class WsServer : public ::testing::TestWithParam<std::chrono::nanoseconds> {};

// A message data frame is 13 bytes of header (opcode, id, time) and the sample, so payloads of
// 112/113 and 65522/65523 bytes put the frame on either side of the 7-bit (125) and 16-bit
// (65535) length encodings of RFC 6455 section 5.2; 0 and 200000 are the smallest and a 64-bit
// length. Each arrives whole, in the order broadcast, with its time stamp.
TEST_P(WsServer, SamplesOfEveryLengthEncodingArriveWholeAndInOrder) {
  Server server(options(GetParam()), [](const std::string&, auto) { return std::nullopt; });
  Client client(server);
  const std::vector<std::size_t> sizes = {0, 1, 112, 113, 114, 1000, 65522, 65523, 65524, 200000};
  for (std::size_t i = 0; i < sizes.size(); ++i)
    server.broadcast(kChannel, 1000 + i, payload(sizes[i]));
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const auto m = client.read_message();
    EXPECT_EQ(m.opcode, 0x01);
    EXPECT_EQ(m.subscription, kSubscription);
    EXPECT_EQ(m.time_ns, 1000 + i);
    EXPECT_EQ(m.payload, payload(sizes[i])) << "sample " << i << " of " << sizes[i] << " bytes";
  }
}

// The server's answer to a ping is written by Beast into the same outbox as the server's data
// frames: it must arrive between whole frames, never inside one.
TEST_P(WsServer, APingDuringABurstIsAnsweredBetweenWholeFrames) {
  Server server(options(GetParam()), [](const std::string&, auto) { return std::nullopt; });
  Client client(server);
  for (int i = 0; i < 200; ++i) server.broadcast(kChannel, i, payload(300 + i));
  client.ws.ping("are you there");
  for (int i = 200; i < 400; ++i) server.broadcast(kChannel, i, payload(300 + i));
  for (int i = 0; i < 400; ++i) {
    const auto m = client.read_message();
    ASSERT_EQ(m.time_ns, static_cast<std::uint64_t>(i));
    ASSERT_EQ(m.payload, payload(300 + i));
  }
  // The pong may still be behind the last data frame: one more sample brings it at the latest.
  server.broadcast(kChannel, 400, payload(1));
  client.read_message();
  ASSERT_EQ(client.pongs.size(), 1u);
  EXPECT_EQ(client.pongs[0], "are you there");
}

// A frame over max_frame_bytes ends the connection with close code 1009 (RFC 6455 section
// 7.4.1, "too big"), which Beast writes through the outbox before it tears the socket down.
TEST_P(WsServer, AFrameOverTheLimitIsAnsweredWithCloseTooBig) {
  auto o = options(GetParam());
  o.max_frame_bytes = 1000;
  Server server(o, [](const std::string&, auto) { return std::nullopt; });
  Client client(server);
  client.ws.binary(true);
  client.ws.write(asio::buffer(std::vector<std::uint8_t>(2000, 0x01)));
  beast::flat_buffer b;
  beast::error_code ec;
  client.ws.read(b, ec);
  // The read ends in an error either way: closed, or the socket's own when the server has
  // already dropped it by the time Beast answers the close. The close frame came first.
  EXPECT_TRUE(ec);
  EXPECT_EQ(client.ws.reason().code, websocket::close_code::too_big);
}

// A client's close is answered with the server's close, and the client is forgotten.
TEST_P(WsServer, AClientsCloseIsAnsweredAndTheClientForgotten) {
  Server server(options(GetParam()), [](const std::string&, auto) { return std::nullopt; });
  {
    Client client(server);
    server.broadcast(kChannel, 1, payload(10));
    client.read_message();
    beast::error_code ec;
    client.ws.close(websocket::close_code::normal, ec);  // returns once the answer is read
    EXPECT_FALSE(ec) << ec.message();
  }
  for (auto end = std::chrono::steady_clock::now() + 5s; server.stats().clients > 0;) {
    ASSERT_LT(std::chrono::steady_clock::now(), end) << "the closed client is still served";
    std::this_thread::sleep_for(2ms);
  }
}

// Flush period 0: every sample is written at once; 10 ms: the samples wait for the flush and
// leave together (ServerOptions::flush_period).
INSTANTIATE_TEST_SUITE_P(FlushPeriods, WsServer, ::testing::Values(0ms, 10ms),
                         [](const auto& p) { return p.param.count() == 0 ? "AtOnce" : "Flushed"; });

}  // namespace
}  // namespace bolter::bridge
