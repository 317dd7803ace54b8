// The project transport (bolter::transport) ping/pong: the same harness as the raw rows, with the
// participant, writer and reader of the project API and a listener-driven reader (on_sample).
#include <bolter/transport/transport.hpp>

#include "raw_qos.hpp"
#include "role.hpp"

namespace bolter::bench {

namespace {

namespace bt = bolter::transport;
using bolter::msg::JointState;

class TransportEndpoint final : public Endpoint {
 public:
  TransportEndpoint(const RoleConfig& cfg, OnEcho on_echo)
      : is_ping_(cfg.role == "ping"), on_echo_(std::move(on_echo)) {
    const std::string type(bolter::msgs::type_name<JointState>());
    participant_.emplace(bt::Participant::create(
        {.vendor = bt::parse_vendor(cfg.vendor),
         .domain = cfg.domain,
         .name = "bolter-bench-rtt-" + cfg.role,
         .extra_topics = {{cfg.topic_ping, type, cfg.qos}, {cfg.topic_pong, type, cfg.qos}}}));
    const std::string& out_name = is_ping_ ? cfg.topic_ping : cfg.topic_pong;
    const std::string& in_name = is_ping_ ? cfg.topic_pong : cfg.topic_ping;
    writer_ = participant_->create_writer<JointState>(out_name, cfg.qos);
    bt::ReaderOptions<JointState> ro{.profile = cfg.qos};
    if (is_ping_) {
      ro.on_sample = [this](const JointState& s) { on_echo_(s.header().seq()); };
    } else {
      ro.on_sample = [this](const JointState& s) {
        try {
          writer_.write(s);
        } catch (const bt::Error&) {
          // A failed echo is a lost sample; the ping resends. Never unwind into the vendor.
        }
      };
    }
    reader_ = participant_->create_reader<JointState>(in_name, ro);
    out_.joint(kPingJoint);
  }

  ~TransportEndpoint() override {
    reader_ = {};  // the reader first: no callback may use the writer after this
    writer_ = {};
    participant_.reset();
  }

  bool matched() override { return writer_.status().matched > 0 && reader_.status().matched > 0; }

  void send(std::uint64_t seq) override {
    out_.header().seq(seq);
    writer_.write(out_);
  }

 private:
  const bool is_ping_;
  OnEcho on_echo_;
  std::optional<bt::Participant> participant_;
  bt::Writer<JointState> writer_;
  bt::Reader<JointState> reader_;
  JointState out_;
};

}  // namespace

std::unique_ptr<Endpoint> make_transport_endpoint(const RoleConfig& cfg, OnEcho on_echo) {
  return std::make_unique<TransportEndpoint>(cfg, std::move(on_echo));
}

}  // namespace bolter::bench
