// The plain-UDP floor loop: blocking sockets on loopback, one receive thread in the plant (the
// shape of a DDS listener thread), datagrams as large as the serialized samples.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <thread>

#include "loop_core.hpp"
#include "udp_util.hpp"

namespace bolter::bench::loop {

namespace {

// Serialized sizes of bolter::msg::JointState (80 B, see role.hpp) and ValveCommand (4 B
// encapsulation + joint and padding 8 + SampleHeader 24 + state_tick 8 + spool 8 + hold 1 = 53).
constexpr std::size_t kStateBytes = 80;
constexpr std::size_t kCommandBytes = 53;

struct StateWire {
  std::uint64_t tick;
  double q;
  std::uint8_t pad[kStateBytes - 16];
};
struct CommandWire {
  std::uint64_t tick;
  double u;
  std::uint8_t joint;
  std::uint8_t pad[kCommandBytes - 17];
};

using udp::fail;
using udp::kRecvTimeout;
using udp::loopback;

int bound_socket(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) fail("socket");
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &kRecvTimeout, sizeof kRecvTimeout) != 0)
    fail("setsockopt(SO_RCVTIMEO)");
  const sockaddr_in self = loopback(port);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&self), sizeof self) != 0) fail("bind");
  return fd;
}

class UdpPlant final : public PlantTransport {
 public:
  UdpPlant(const Config& cfg, Plant& plant) : fd_(bound_socket(cfg.udp_port)) {
    for (int j = 1; j <= kJoints; ++j)
      peers_[static_cast<std::size_t>(j - 1)] = loopback(cfg.udp_port + j);
    rx_ = std::thread([this, &plant] {
      CommandWire c{};
      while (!stop_.load(std::memory_order_relaxed)) {
        if (::recv(fd_, &c, sizeof c, 0) == static_cast<ssize_t>(sizeof c))
          plant.on_command(c.joint, c.tick, c.u);
      }
    });
  }
  ~UdpPlant() override {
    stop_ = true;
    rx_.join();
    ::close(fd_);
  }
  bool matched() override { return true; }  // no discovery: the orchestrator starts us last
  void publish(std::uint64_t tick, const std::array<double, kJoints>& q) override {
    StateWire s{};
    s.tick = tick;
    for (std::size_t j = 0; j < kJoints; ++j) {
      s.q = q[j];
      ::sendto(fd_, &s, sizeof s, 0, reinterpret_cast<const sockaddr*>(&peers_[j]),
               sizeof peers_[j]);
    }
  }

 private:
  int fd_;
  std::array<sockaddr_in, kJoints> peers_{};
  std::atomic<bool> stop_{false};
  std::thread rx_;
};

}  // namespace

std::unique_ptr<PlantTransport> make_udp_plant(const Config& cfg, Plant& plant) {
  return std::make_unique<UdpPlant>(cfg, plant);
}

void run_udp_controller(const Config& cfg, const std::function<bool()>& stop) {
  const int fd = bound_socket(cfg.udp_port + cfg.joint);
  const sockaddr_in plant = loopback(cfg.udp_port);
  StateWire s{};
  CommandWire c{};
  c.joint = static_cast<std::uint8_t>(cfg.joint);
  while (!stop()) {
    if (::recv(fd, &s, sizeof s, 0) != static_cast<ssize_t>(sizeof s)) continue;
    c.tick = s.tick;
    c.u = controller_command(cfg.joint, s.q);
    ::sendto(fd, &c, sizeof c, 0, reinterpret_cast<const sockaddr*>(&plant), sizeof plant);
  }
  ::close(fd);
}

}  // namespace bolter::bench::loop
