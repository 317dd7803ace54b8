// Raw Fast DDS 2.9 ping/pong: DomainParticipant, DataWriter and DataReader with the fastddsgen
// JointState type support, sample taken and written from the reader's listener. No project code.
#include <bolter_gen/fast/bolterPubSubTypes.h>

#include <algorithm>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>

#include "raw_qos.hpp"
#include "role.hpp"

namespace bolter::bench {

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

template <class Qos>
void apply(Qos& q, const RawQos& r) {
  q.reliability().kind =
      r.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      r.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = r.keep_all ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = r.depth;
  if (r.deadline_ns) {
    q.deadline().period =
        eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(*r.deadline_ns / 1'000'000'000),
                                       static_cast<std::uint32_t>(*r.deadline_ns % 1'000'000'000));
  }
  // The other policies the transport's Fast DDS backend sets on every endpoint (so the QoS is
  // the same, not just the profile): 100 ms max blocking, 64 instances of `depth` samples, and
  // data-sharing off.
  constexpr std::int32_t kMaxInstances = 64;
  constexpr std::int32_t kKeepAllPerInstance = 1000;
  constexpr std::int32_t kMaxPreallocated = 100;
  const std::int32_t per_instance = r.keep_all ? kKeepAllPerInstance : r.depth;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 100'000'000);
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = per_instance;
  q.resource_limits().max_samples = kMaxInstances * per_instance;
  q.resource_limits().allocated_samples = std::min(per_instance, kMaxPreallocated);
  q.data_sharing().off();
}

template <class T>
T* check(T* p, const char* what) {
  if (p == nullptr) {
    throw std::runtime_error(std::string("Fast DDS: cannot create ") + what);
  }
  return p;
}

class RawFastEndpoint final : public Endpoint, public fdds::DataReaderListener {
 public:
  RawFastEndpoint(const RoleConfig& cfg, OnEcho on_echo)
      : is_ping_(cfg.role == "ping"), on_echo_(std::move(on_echo)) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    // Without this the XML default profile (FASTRTPS_DEFAULT_PROFILES_FILE) is not applied.
    factory->load_profiles();
    participant_ =
        check(factory->create_participant(cfg.domain, factory->get_default_participant_qos()),
              "participant");
    fdds::TypeSupport type(new bolter::msg::JointStatePubSubType());
    type.register_type(participant_);
    const std::string& out_name = is_ping_ ? cfg.topic_ping : cfg.topic_pong;
    const std::string& in_name = is_ping_ ? cfg.topic_pong : cfg.topic_ping;
    auto* out_topic =
        check(participant_->create_topic(out_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT),
              "topic");
    auto* in_topic =
        check(participant_->create_topic(in_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT),
              "topic");
    const RawQos qos = raw_qos_for_profile(cfg.qos);
    auto* pub = check(participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT), "publisher");
    fdds::DataWriterQos wq = pub->get_default_datawriter_qos();
    apply(wq, qos);
    writer_ = check(pub->create_datawriter(out_topic, wq), "data writer");
    auto* sub = check(participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT), "subscriber");
    fdds::DataReaderQos rq = sub->get_default_datareader_qos();
    apply(rq, qos);
    reader_ = check(sub->create_datareader(in_topic, rq, this, fdds::StatusMask::data_available()),
                    "data reader");
    out_.joint(kPingJoint);
  }

  ~RawFastEndpoint() override {
    reader_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  bool matched() override {
    fdds::PublicationMatchedStatus pm;
    fdds::SubscriptionMatchedStatus sm;
    writer_->get_publication_matched_status(pm);
    reader_->get_subscription_matched_status(sm);
    return pm.current_count > 0 && sm.current_count > 0;
  }

  void send(std::uint64_t seq) override {
    out_.header().seq(seq);
    writer_->write(&out_);
  }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&in_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {
        continue;
      }
      if (is_ping_) {
        on_echo_(in_.header().seq());
      } else {
        writer_->write(&in_);
      }
    }
  }

 private:
  const bool is_ping_;
  OnEcho on_echo_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  bolter::msg::JointState out_;
  bolter::msg::JointState in_;
};

}  // namespace

std::unique_ptr<Endpoint> make_raw_fast_endpoint(const RoleConfig& cfg, OnEcho on_echo) {
  return std::make_unique<RawFastEndpoint>(cfg, std::move(on_echo));
}

}  // namespace bolter::bench
