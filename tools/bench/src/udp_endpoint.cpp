// Plain UDP loopback ping-pong: the floor any DDS setup is compared with. Blocking sockets, one
// receive thread per side (the same shape as a DDS listener thread), payload as large as a
// serialized JointState.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include "role.hpp"
#include "udp_util.hpp"

namespace bolter::bench {

namespace {

using udp::fail;
using udp::kRecvTimeout;
using udp::loopback;

class UdpEndpoint final : public Endpoint {
 public:
  UdpEndpoint(const RoleConfig& cfg, OnEcho on_echo)
      : is_ping_(cfg.role == "ping"), on_echo_(std::move(on_echo)) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) {
      fail("socket");
    }
    if (::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &kRecvTimeout, sizeof kRecvTimeout) != 0) {
      fail("setsockopt(SO_RCVTIMEO)");
    }
    sockaddr_in self = loopback(0);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&self), sizeof self) != 0) {
      fail("bind");
    }
    socklen_t len = sizeof self;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&self), &len) != 0) {
      fail("getsockname");
    }
    port_ = ntohs(self.sin_port);
    if (is_ping_) {
      if (cfg.udp_port <= 0) {
        throw std::invalid_argument("the UDP ping needs the pong's --udp-port");
      }
      sockaddr_in peer = loopback(cfg.udp_port);
      if (::connect(fd_, reinterpret_cast<sockaddr*>(&peer), sizeof peer) != 0) {
        fail("connect");
      }
    }
    thread_ = std::thread([this] { receive_loop(); });
  }

  ~UdpEndpoint() override {
    stop_.store(true);
    thread_.join();
    ::close(fd_);
  }

  bool matched() override { return true; }

  void send(std::uint64_t seq) override {
    std::array<unsigned char, kJointStateWireBytes> buf{};
    std::memcpy(buf.data(), &seq, sizeof seq);
    (void)::send(fd_, buf.data(), buf.size(), 0);  // a failed send is a lost ping (resent)
  }

  std::string ready_info() override { return "port=" + std::to_string(port_); }

 private:
  void receive_loop() {
    std::array<unsigned char, kJointStateWireBytes> buf{};
    while (!stop_.load(std::memory_order_relaxed)) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n =
          ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n < static_cast<ssize_t>(sizeof(std::uint64_t))) {
        continue;  // timeout (shutdown check) or a runt datagram
      }
      if (is_ping_) {
        std::uint64_t seq = 0;
        std::memcpy(&seq, buf.data(), sizeof seq);
        on_echo_(seq);
      } else {
        (void)::sendto(fd_, buf.data(), static_cast<std::size_t>(n), 0,
                       reinterpret_cast<sockaddr*>(&from), len);
      }
    }
  }

  const bool is_ping_;
  OnEcho on_echo_;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

std::unique_ptr<Endpoint> make_udp_endpoint(const RoleConfig& cfg, OnEcho on_echo) {
  return std::make_unique<UdpEndpoint>(cfg, std::move(on_echo));
}

}  // namespace bolter::bench
