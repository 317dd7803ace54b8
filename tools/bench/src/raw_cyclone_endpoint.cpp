// Raw Cyclone DDS 0.10 ping/pong: C API with the idlc JointState descriptor, dds_take into the
// idlc C struct and dds_write from the reader's data-available listener. No project code.
#include <bolter_gen/cyclone/bolter.h>
#include <dds/dds.h>

#include <stdexcept>
#include <string>

#include "raw_qos.hpp"
#include "role.hpp"

namespace bolter::bench {

namespace {

dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0) {
    throw std::runtime_error(std::string("Cyclone DDS: cannot create ") + what + ": " +
                             dds_strretcode(e));
  }
  return e;
}

class RawCycloneEndpoint final : public Endpoint {
 public:
  RawCycloneEndpoint(const RoleConfig& cfg, OnEcho on_echo)
      : is_ping_(cfg.role == "ping"), on_echo_(std::move(on_echo)) {
    participant_ =
        check(dds_create_participant(static_cast<dds_domainid_t>(cfg.domain), nullptr, nullptr),
              "participant");
    const std::string& out_name = is_ping_ ? cfg.topic_ping : cfg.topic_pong;
    const std::string& in_name = is_ping_ ? cfg.topic_pong : cfg.topic_ping;
    const dds_entity_t out_topic = check(dds_create_topic(participant_, &bolter_msg_JointState_desc,
                                                          out_name.c_str(), nullptr, nullptr),
                                         "topic");
    const dds_entity_t in_topic = check(dds_create_topic(participant_, &bolter_msg_JointState_desc,
                                                         in_name.c_str(), nullptr, nullptr),
                                        "topic");
    const RawQos r = raw_qos_for_profile(cfg.qos);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, r.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_durability(
        q, r.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, r.keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, r.depth);
    if (r.deadline_ns) {
      dds_qset_deadline(q, *r.deadline_ns);
    }
    // The other policies the transport's Cyclone backend sets on every endpoint, so the QoS is
    // the same: XCDR1 only, and no auto-dispose of unregistered instances.
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(q, 1, &xcdr1);
    dds_qset_writer_data_lifecycle(q, false);
    writer_ = check(dds_create_writer(participant_, out_topic, q, nullptr), "writer");
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, &RawCycloneEndpoint::on_data_available);
    reader_ = check(dds_create_reader(participant_, in_topic, q, l), "reader");
    dds_delete_listener(l);
    dds_delete_qos(q);
    out_ = bolter_msg_JointState{};
    out_.joint = kPingJoint;
  }

  ~RawCycloneEndpoint() override { dds_delete(participant_); }

  bool matched() override {
    dds_publication_matched_status_t pm{};
    dds_subscription_matched_status_t sm{};
    dds_get_publication_matched_status(writer_, &pm);
    dds_get_subscription_matched_status(reader_, &sm);
    return pm.current_count > 0 && sm.current_count > 0;
  }

  void send(std::uint64_t seq) override {
    out_.header.seq = seq;
    dds_write(writer_, &out_);
  }

 private:
  static void on_data_available(dds_entity_t reader, void* arg) {
    auto* self = static_cast<RawCycloneEndpoint*>(arg);
    void* samples[1] = {&self->in_};
    dds_sample_info_t info;
    while (dds_take(reader, samples, &info, 1, 1) > 0) {
      if (!info.valid_data) {
        continue;
      }
      if (self->is_ping_) {
        self->on_echo_(self->in_.header.seq);
      } else {
        dds_write(self->writer_, &self->in_);
      }
    }
  }

  const bool is_ping_;
  OnEcho on_echo_;
  dds_entity_t participant_ = 0;
  dds_entity_t writer_ = 0;
  dds_entity_t reader_ = 0;
  bolter_msg_JointState out_{};
  bolter_msg_JointState in_{};
};

}  // namespace

std::unique_ptr<Endpoint> make_raw_cyclone_endpoint(const RoleConfig& cfg, OnEcho on_echo) {
  return std::make_unique<RawCycloneEndpoint>(cfg, std::move(on_echo));
}

}  // namespace bolter::bench
