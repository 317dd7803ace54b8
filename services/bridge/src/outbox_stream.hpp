#pragma once
// The stream under the bridge's beast::websocket::stream: reads go straight to the TCP stream,
// and every write is appended to an outbox that its owner (the server's Connection) sends. The
// owner appends its data frames to the same outbox (append_frame), so that a burst of samples
// and beast's own writes (the upgrade response, pongs, a close, keep-alive pings) leave in the
// order they were made, in one send per burst rather than one send per message.
//
// A write of beast's completes once its bytes are on the socket, not when they are appended:
// beast tears the connection down after its close frame completes, which must then have left.
//
// Everything here runs on the connection's I/O thread.
#include <boost/asio/associated_executor.hpp>
#include <boost/asio/async_result.hpp>
#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/core/role.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/teardown.hpp>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace bolter::bridge {

// RFC 6455 section 5.2: one unfragmented (FIN) frame from the server, so unmasked (section 5.1),
// with the payload length in 7, 7+16 or 7+64 bits (network byte order).
enum class Opcode : std::uint8_t { kText = 0x1, kBinary = 0x2 };
void append_frame(std::vector<std::uint8_t>& out, Opcode opcode,
                  std::span<const std::uint8_t> payload);

class OutboxStream {
 public:
  using executor_type = boost::beast::tcp_stream::executor_type;

  // A write of beast's, waiting for its bytes to be sent.
  struct PendingWrite {
    virtual ~PendingWrite() = default;
    virtual void complete(boost::beast::error_code ec) = 0;
  };
  // What one send takes: the outbox's bytes and beast's writes among them.
  struct Batch {
    std::vector<std::uint8_t> bytes;
    std::vector<std::unique_ptr<PendingWrite>> writes;
    // Completes beast's writes (posted to their executors, never run inline).
    void complete(boost::beast::error_code ec) {
      for (auto& w : writes) w->complete(ec);
      writes.clear();
    }
  };

  explicit OutboxStream(boost::asio::ip::tcp::socket socket) : next_(std::move(socket)) {}

  executor_type get_executor() noexcept { return next_.get_executor(); }
  boost::beast::tcp_stream& next_layer() noexcept { return next_; }

  template <class MutableBuffers, class Handler>
  auto async_read_some(const MutableBuffers& buffers, Handler&& handler) {
    return next_.async_read_some(buffers, std::forward<Handler>(handler));
  }

  template <class ConstBuffers, class Handler>
  auto async_write_some(const ConstBuffers& buffers, Handler&& handler) {
    return boost::asio::async_initiate<Handler, void(boost::beast::error_code, std::size_t)>(
        [this](auto h, const ConstBuffers& b) {
          const std::size_t n = boost::asio::buffer_size(b);
          const std::size_t at = batch_.bytes.size();
          batch_.bytes.resize(at + n);
          boost::asio::buffer_copy(boost::asio::buffer(batch_.bytes.data() + at, n), b);
          // A close frame's first byte is FIN | 0x8 (RFC 6455 section 5.5.1).
          if (frames_ && n > 0 && (batch_.bytes[at] & 0x0f) == 0x8) closing_ = true;
          batch_.writes.push_back(
              std::make_unique<Pending<decltype(h)>>(std::move(h), n, get_executor()));
          if (wake_) wake_();
        },
        handler, buffers);
  }

  // The owner's side.
  // Called after each write of beast's is appended (the owner then sends when it can).
  void on_write(std::function<void()> wake) { wake_ = std::move(wake); }
  // From here on what beast writes are WebSocket frames (the upgrade response is written).
  void upgraded() { frames_ = true; }
  // Beast has written a close frame: no data frame may follow it (RFC 6455 section 5.5.1).
  bool closing() const { return closing_; }
  std::vector<std::uint8_t>& outbox() { return batch_.bytes; }
  bool empty() const { return batch_.bytes.empty(); }
  Batch take() { return std::exchange(batch_, Batch{}); }

 private:
  template <class Handler>
  struct Pending : PendingWrite {
    Pending(Handler h, std::size_t n, executor_type ex)
        : handler(std::move(h)), bytes(n), io(std::move(ex)) {}
    void complete(boost::beast::error_code ec) override {
      const auto ex = boost::asio::get_associated_executor(handler, io);
      boost::asio::post(ex, boost::beast::bind_front_handler(std::move(handler), ec,
                                                             ec ? std::size_t{0} : bytes));
    }
    Handler handler;
    std::size_t bytes;
    executor_type io;
  };

  boost::beast::tcp_stream next_;
  Batch batch_;
  std::function<void()> wake_;
  bool frames_ = false, closing_ = false;
};

// How beast's websocket::stream ends the connection under it (found by argument-dependent
// lookup): as for the TCP stream itself.
inline void teardown(boost::beast::role_type role, OutboxStream& s, boost::beast::error_code& ec) {
  using boost::beast::websocket::teardown;
  teardown(role, s.next_layer(), ec);
}
template <class Handler>
void async_teardown(boost::beast::role_type role, OutboxStream& s, Handler&& handler) {
  using boost::beast::websocket::async_teardown;
  async_teardown(role, s.next_layer(), std::forward<Handler>(handler));
}

}  // namespace bolter::bridge
