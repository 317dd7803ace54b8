#include "ws_server.hpp"

#include "outbox_stream.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <charconv>
#include <cmath>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace bolter::bridge {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

bool constant_time_equal(std::string_view a, std::string_view b) {
  // Every byte of the longer one is looked at whatever the contents; the lengths are compared
  // in the same pass.
  const std::size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = static_cast<unsigned char>(i < a.size() ? a[i] : 0);
    const auto y = static_cast<unsigned char>(i < b.size() ? b[i] : 0);
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

namespace {

constexpr auto kShutdownGrace = std::chrono::milliseconds(200);
// A client's queued frames are framed into its outbox while the outbox holds less than this; a
// client that reads slower than it is sent to keeps the rest queued, where the oldest samples
// give way (ServerOptions::max_queued_frames).
constexpr std::size_t kMaxOutboxBytes = 256 * 1024;

// The value of `key` in the query of a request target ("/?token=abc&x=1"), percent-decoding
// not applied (a token is printable ASCII without '&'); nothing when absent.
std::optional<std::string> query_value(std::string_view target, std::string_view key) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return std::nullopt;
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    const auto eq = pair.find('=');
    if (pair.substr(0, eq) == key)
      return std::string(eq == std::string_view::npos ? std::string_view{} : pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return std::nullopt;
}

// True when the comma-separated Sec-WebSocket-Protocol list offers `wanted`.
bool offers(std::string_view list, std::string_view wanted) {
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == wanted) return true;
    if (comma == std::string_view::npos) break;
    list = list.substr(comma + 1);
  }
  return false;
}

struct Frame {
  bool binary = false;
  std::string text;
  std::vector<std::uint8_t> bytes;
};

}  // namespace

class Connection;

// The latest sample of one instance of a latched channel.
struct LatchedSample {
  std::uint64_t receive_ns = 0;
  std::vector<std::byte> cdr;
};

struct Server::Impl : std::enable_shared_from_this<Server::Impl> {
  ServerOptions opt;
  Publish publish;
  std::set<std::uint32_t> latched_ids;  // the channels marked latched
  std::set<std::uint32_t> urgent_ids;   // the channels marked every_sample: written at once
  std::mutex latched_mutex;
  // channel id -> instance key -> its latest sample
  std::map<std::uint32_t, std::map<std::string, LatchedSample, std::less<>>> latched;
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  mutable std::mutex clients_mutex;
  std::vector<std::shared_ptr<Connection>> clients;
  std::atomic<std::uint64_t> connections{0}, sent{0}, dropped{0}, refused{0}, published{0};
  std::uint64_t next_session = 0;

  // Runs on the I/O thread while a client is connected: every flush_period, each client's
  // queued samples are written.
  asio::steady_timer flush_timer{ioc};
  bool flushing = false;  // I/O thread only

  void do_accept();
  void start_flushing();
  void remove(const Connection* c) {
    const std::lock_guard lock(clients_mutex);
    std::erase_if(clients, [&](const auto& p) { return p.get() == c; });
  }
  void subscriptions_changed() const {
    if (opt.on_subscriptions_changed) opt.on_subscriptions_changed();
  }
  void keep_latched(std::uint32_t channel_id, std::uint64_t receive_ns,
                    std::span<const std::byte> cdr, std::string_view instance) {
    const std::lock_guard lock(latched_mutex);
    auto& by_instance = latched[channel_id];
    auto it = by_instance.find(instance);
    if (it == by_instance.end()) {
      if (by_instance.size() >= foxglove::ClientSession::kMaxInstances) return;
      it = by_instance.emplace(std::string(instance), LatchedSample{}).first;
    }
    it->second.receive_ns = receive_ns;
    it->second.cdr.assign(cdr.begin(), cdr.end());
  }
  // Copies of the latched samples of `channel_id` (instance key, sample).
  std::vector<std::pair<std::string, LatchedSample>> latched_of(std::uint32_t channel_id) {
    const std::lock_guard lock(latched_mutex);
    const auto it = latched.find(channel_id);
    if (it == latched.end()) return {};
    return {it->second.begin(), it->second.end()};
  }
};

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, std::shared_ptr<Server::Impl> server)
      : ws_(std::move(socket)),
        server_(std::move(server)),
        session_(server_->opt.channels, server_->opt.writable_topics, server_->opt.limits) {
    // Beast's own writes wait in the outbox too; they are sent as soon as the socket is free.
    ws_.next_layer().on_write([this] { send(); });
  }

  void start() { read_request(); }

  // Shutdown: the socket closed, every operation on it ends.
  void abort() {
    close();
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

  // From the DDS loop: queue a sample when the session admits it.
  void offer(std::uint32_t channel_id, std::uint64_t receive_ns, std::span<const std::byte> cdr,
             std::string_view instance) {
    bool post = false;
    {
      const std::lock_guard lock(mutex_);
      if (!open_ || !queue_sample_locked(channel_id, receive_ns, cdr, instance)) return;
      // A rate-limited sample waits for the flush (ServerOptions::flush_period).
      if (server_->opt.flush_period.count() > 0 && !server_->urgent_ids.contains(channel_id))
        return;
      post = !kick_posted_;
      kick_posted_ = true;
    }
    if (post) asio::post(ws_.get_executor(), [self = shared_from_this()] { self->kick(); });
  }

 private:
  // With mutex_ held: queues the sample if the session admits it; whether it did.
  bool queue_sample_locked(std::uint32_t channel_id, std::uint64_t receive_ns,
                           std::span<const std::byte> cdr, std::string_view instance) {
    const auto sub = session_.admit(channel_id, receive_ns, instance);
    if (!sub) return false;
    Frame f;
    f.binary = true;
    foxglove::message_data(
        *sub, receive_ns, {reinterpret_cast<const std::uint8_t*>(cdr.data()), cdr.size()}, f.bytes);
    push_locked(std::move(f));
    ++server_->sent;
    return true;
  }

  // The oldest sample goes when the queue is full (an oldest status or advertisement only when
  // there is no sample to drop: a client that floods refusals without reading loses answers).
  void push_locked(Frame f) {
    if (queue_.size() >= server_->opt.max_queued_frames) {
      auto it = std::find_if(queue_.begin(), queue_.end(), [](const Frame& q) { return q.binary; });
      if (it == queue_.end()) it = queue_.begin();
      queue_.erase(it);
      ++server_->dropped;
    }
    queue_.push_back(std::move(f));
  }
  void push_text(std::string text) {
    Frame f;
    f.text = std::move(text);
    push_locked(std::move(f));
  }

  void read_request() {
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
    parser_.emplace();
    parser_->body_limit(4096);
    http::async_read(beast::get_lowest_layer(ws_), buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (!ec) self->on_request();
                     });
  }

  // Writes a plain HTTP response, then ends the connection (every such response closes it).
  void write_and_close(std::shared_ptr<http::response<http::string_body>> res) {
    res->keep_alive(false);
    http::async_write(beast::get_lowest_layer(ws_), *res,
                      [self = shared_from_this(), res](beast::error_code, std::size_t) {
                        beast::error_code ignored;
                        beast::get_lowest_layer(self->ws_).socket().shutdown(
                            tcp::socket::shutdown_send, ignored);
                      });
  }

  void reject(http::status status, std::string why) {
    auto res = std::make_shared<http::response<http::string_body>>(status, 11);
    res->set(http::field::server, server_->opt.server_name);
    res->set(http::field::content_type, "text/plain");
    res->body() = why + "\n";
    res->prepare_payload();
    write_and_close(std::move(res));
  }

  // A plain HTTP request: the web HMI's files (StaticSite), then the connection is closed.
  void serve_file(const http::request<http::string_body>& req) {
    const auto method = req.method_string();
    const auto target = req.target();
    const StaticReply r = server_->opt.site.get(std::string_view(method.data(), method.size()),
                                                std::string_view(target.data(), target.size()));
    auto res = std::make_shared<http::response<http::string_body>>(
        static_cast<http::status>(r.status), 11);
    res->set(http::field::server, server_->opt.server_name);
    res->set(http::field::content_type, r.content_type);
    res->set(http::field::cache_control, "no-cache");
    res->set("X-Content-Type-Options", "nosniff");
    if (r.status == 405) res->set(http::field::allow, "GET, HEAD");
    res->body() = r.body;
    res->prepare_payload();
    if (req.method() == http::verb::head) res->body().clear();  // Content-Length stays
    write_and_close(std::move(res));
  }

  void on_request() {
    const auto& req = parser_->get();
    if (!websocket::is_upgrade(req)) return serve_file(req);
    const auto protocols = req[http::field::sec_websocket_protocol];
    if (!offers(std::string_view(protocols.data(), protocols.size()), foxglove::kSubprotocol))
      return reject(http::status::bad_request,
                    fmt::format("the WebSocket upgrade must offer the subprotocol {}",
                                foxglove::kSubprotocol));
    const auto& opt = server_->opt;
    const std::string_view target(req.target().data(), req.target().size());
    std::set<std::string> writable = opt.writable_topics;
    auto limits = opt.limits;
    if (opt.token) {
      const auto given = query_value(target, "token");
      if (given && !constant_time_equal(*given, *opt.token))
        return reject(http::status::unauthorized, "the token given with ?token= is not valid");
      if (!given) writable.clear();  // read-only: the session offers no topic to publish on
    }
    // ?rate_hz=R: a client that shows fewer samples (the web HMI) asks for fewer; never more
    // than the server's limit.
    if (const auto rate = query_value(target, "rate_hz")) {
      double hz = 0;
      const auto [end, err] = std::from_chars(rate->data(), rate->data() + rate->size(), hz);
      if (rate->empty() || err != std::errc{} || end != rate->data() + rate->size() || !(hz > 0) ||
          !std::isfinite(hz))
        return reject(http::status::bad_request,
                      fmt::format("?rate_hz='{}' is not a number of samples per second > 0",
                                  rate->substr(0, 40)));
      if (limits.max_rate_hz == 0 || hz < limits.max_rate_hz) limits.max_rate_hz = hz;
    }
    session_ = foxglove::ClientSession(opt.channels, std::move(writable), limits);
    beast::get_lowest_layer(ws_).expires_never();
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(
        websocket::stream_base::decorator([name = opt.server_name](websocket::response_type& res) {
          res.set(http::field::server, name);
          res.set(http::field::sec_websocket_protocol, std::string(foxglove::kSubprotocol));
        }));
    ws_.read_message_max(opt.max_frame_bytes);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->on_accept();
    });
  }

  void on_accept() {
    buffer_.clear();
    ws_.next_layer().upgraded();
    {
      const std::lock_guard lock(mutex_);
      const auto id = fmt::format("bolter-bridge-{}", ++server_->next_session);
      for (auto& text : session_.greeting(server_->opt.server_name, id)) push_text(std::move(text));
      open_ = true;
    }
    {
      const std::lock_guard lock(server_->clients_mutex);
      server_->clients.push_back(shared_from_this());
    }
    ++server_->connections;
    server_->start_flushing();
    kick();
    read_frame();
  }

  void read_frame() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      self->on_frame();
      self->read_frame();
    });
  }

  void on_frame() {
    const auto data = buffer_.cdata();
    const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(data.data()),
                                              data.size());
    std::optional<foxglove::ClientSession::Publish> publish;
    bool subscriptions_may_change = false;
    {
      const std::lock_guard lock(mutex_);
      if (ws_.got_text()) {
        std::vector<std::uint32_t> unsubscribed;  // latched channels this client had not
        for (const auto id : server_->latched_ids)
          if (!session_.subscribes_to(id)) unsubscribed.push_back(id);
        auto errors = session_.on_text(
            std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
        server_->refused += errors.size();
        for (auto& e : errors) push_text(std::move(e));
        subscriptions_may_change = true;
        // A new subscription to a latched channel gets the latest sample of each instance,
        // queued in the same critical section as the subscription: a sample broadcast meanwhile
        // is kept before it is offered, so it is either among these or queued after them.
        for (const auto id : unsubscribed) {
          if (!session_.subscribes_to(id)) continue;
          for (const auto& [instance, s] : server_->latched_of(id))
            queue_sample_locked(id, s.receive_ns, s.cdr, instance);
        }
      } else {
        auto r = session_.on_binary(bytes);
        if (auto* p = std::get_if<foxglove::ClientSession::Publish>(&r)) {
          publish = *p;
        } else {
          ++server_->refused;
          push_text(std::move(std::get<std::string>(r)));
        }
      }
    }
    if (publish) {
      if (auto error = server_->publish(publish->topic, publish->payload)) {
        ++server_->refused;
        const std::lock_guard lock(mutex_);
        push_text(foxglove::status(foxglove::Level::kError, *error));
      } else {
        ++server_->published;
      }
    }
    buffer_.consume(buffer_.size());
    if (subscriptions_may_change) server_->subscriptions_changed();
    kick();
  }

  // Frames what is queued into the outbox (as long as it holds less than kMaxOutboxBytes), then
  // sends (I/O thread).
  void kick() {
    std::deque<Frame> frames;
    {
      const std::lock_guard lock(mutex_);
      kick_posted_ = false;
      if (!open_) return;
      if (ws_.next_layer().outbox().size() < kMaxOutboxBytes) frames.swap(queue_);
    }
    auto& stream = ws_.next_layer();
    if (!stream.closing()) {
      for (const Frame& f : frames) {
        if (f.binary)
          append_frame(stream.outbox(), Opcode::kBinary, f.bytes);
        else
          append_frame(stream.outbox(), Opcode::kText,
                       {reinterpret_cast<const std::uint8_t*>(f.text.data()), f.text.size()});
      }
    }
    send();
  }

  // One write of the whole outbox at a time (I/O thread); when it is done, what has been queued
  // meanwhile goes in the next.
  void send() {
    if (sending_ || ws_.next_layer().empty()) return;
    sending_ = true;
    wire_ = ws_.next_layer().take();
    asio::async_write(ws_.next_layer().next_layer(), asio::buffer(wire_.bytes),
                      [self = shared_from_this()](beast::error_code ec, std::size_t) {
                        self->sending_ = false;
                        self->wire_.complete(ec);
                        self->wire_.bytes.clear();
                        if (ec) return self->close();
                        self->kick();
                      });
  }

  // The client is gone (or broke the protocol's framing): forget it. What was queued for it is
  // freed with it; the DDS loop no longer sees it.
  void close() {
    {
      const std::lock_guard lock(mutex_);
      if (!open_) return;
      open_ = false;
      queue_.clear();
    }
    server_->remove(this);
    server_->subscriptions_changed();
  }

 public:
  // The flush (Server::Impl::start_flushing): what is queued leaves in one send, so that the
  // burst takes as few segments as it fills and wakes the client once rather than once per frame.
  void flush() {
    {
      const std::lock_guard lock(mutex_);
      if (queue_.empty() || !open_) return;
    }
    kick();
  }

  // The channels this client subscribes to, added to `out` (a flag per channel id).
  void subscribed(std::vector<bool>& out) {
    const std::lock_guard lock(mutex_);
    if (!open_) return;
    for (std::uint32_t id = 0; id < out.size(); ++id)
      if (session_.subscribes_to(id)) out[id] = true;
  }

 private:
  websocket::stream<OutboxStream> ws_;
  std::shared_ptr<Server::Impl> server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::mutex mutex_;  // session_, queue_, open_, kick_posted_
  foxglove::ClientSession session_;
  std::deque<Frame> queue_;
  bool open_ = false, kick_posted_ = false;
  OutboxStream::Batch wire_;  // being sent (I/O thread only, as sending_)
  bool sending_ = false;
};

void Server::Impl::start_flushing() {
  if (flushing || opt.flush_period.count() == 0) return;
  flushing = true;
  flush_timer.expires_after(opt.flush_period);
  flush_timer.async_wait([self = shared_from_this()](beast::error_code ec) {
    self->flushing = false;
    if (ec) return;  // cancelled: shutting down
    std::vector<std::shared_ptr<Connection>> connected;
    {
      const std::lock_guard lock(self->clients_mutex);
      connected = self->clients;
    }
    for (const auto& c : connected) c->flush();
    if (!connected.empty()) self->start_flushing();
  });
}

void Server::Impl::do_accept() {
  acceptor.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
    if (!ec) std::make_shared<Connection>(std::move(socket), self)->start();
    if (self->acceptor.is_open()) self->do_accept();
  });
}

Server::Server(ServerOptions options, Publish publish) : impl_(std::make_shared<Impl>()) {
  impl_->opt = std::move(options);
  impl_->publish = std::move(publish);
  for (const auto& c : impl_->opt.channels) {
    if (c.latched) impl_->latched_ids.insert(c.id);
    if (c.every_sample) impl_->urgent_ids.insert(c.id);
  }
  beast::error_code ec;
  const auto address = asio::ip::make_address(impl_->opt.host, ec);
  if (ec) throw std::runtime_error(fmt::format("'{}' is not an IP address", impl_->opt.host));
  const tcp::endpoint ep(address, impl_->opt.port);
  const auto where = fmt::format("{}:{}", impl_->opt.host, impl_->opt.port);
  auto& a = impl_->acceptor;
  if (a.open(ep.protocol(), ec); ec)
    throw std::runtime_error(fmt::format("cannot open a socket for {}: {}", where, ec.message()));
  a.set_option(asio::socket_base::reuse_address(true), ec);
  if (a.bind(ep, ec); ec)
    throw std::runtime_error(fmt::format("cannot listen on {}: {}", where, ec.message()));
  if (a.listen(asio::socket_base::max_listen_connections, ec); ec)
    throw std::runtime_error(fmt::format("cannot listen on {}: {}", where, ec.message()));
  impl_->do_accept();
  impl_->thread = std::thread([impl = impl_] { impl->ioc.run(); });
}

// Every socket closed on the I/O thread, so that the operations on them end and free their
// connections; whatever has not ended after kShutdownGrace is abandoned with the thread.
Server::~Server() {
  asio::post(impl_->ioc, [impl = impl_] {
    beast::error_code ignored;
    impl->acceptor.close(ignored);
    impl->flush_timer.cancel();
    std::vector<std::shared_ptr<Connection>> clients;
    {
      const std::lock_guard lock(impl->clients_mutex);
      clients.swap(impl->clients);
    }
    for (const auto& c : clients) c->abort();
    auto timer = std::make_shared<asio::steady_timer>(impl->ioc, kShutdownGrace);
    timer->async_wait([impl, timer](beast::error_code) { impl->ioc.stop(); });
  });
  impl_->thread.join();
}

std::uint16_t Server::port() const { return impl_->acceptor.local_endpoint().port(); }

void Server::broadcast(std::uint32_t channel_id, std::uint64_t receive_ns,
                       std::span<const std::byte> cdr, std::string_view instance) {
  if (impl_->latched_ids.contains(channel_id))
    impl_->keep_latched(channel_id, receive_ns, cdr, instance);
  // The I/O thread takes this lock only to add or remove a client, never while it writes.
  const std::lock_guard lock(impl_->clients_mutex);
  for (const auto& c : impl_->clients) c->offer(channel_id, receive_ns, cdr, instance);
}

std::vector<std::uint32_t> Server::subscribed_channels() const {
  std::uint32_t max_id = 0;
  for (const auto& c : impl_->opt.channels) max_id = std::max(max_id, c.id);
  std::vector<bool> subscribed(max_id + 1, false);
  {
    const std::lock_guard lock(impl_->clients_mutex);
    for (const auto& c : impl_->clients) c->subscribed(subscribed);
  }
  std::vector<std::uint32_t> ids;
  for (std::uint32_t id = 0; id < subscribed.size(); ++id)
    if (subscribed[id]) ids.push_back(id);
  return ids;
}

ServerStats Server::stats() const {
  ServerStats s;
  {
    const std::lock_guard lock(impl_->clients_mutex);
    s.clients = impl_->clients.size();
  }
  s.connections = impl_->connections;
  s.sent = impl_->sent;
  s.dropped = impl_->dropped;
  s.refused = impl_->refused;
  s.published = impl_->published;
  return s;
}

}  // namespace bolter::bridge
