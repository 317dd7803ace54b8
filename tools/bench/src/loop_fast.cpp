// The raw Fast DDS floor loop: DomainParticipant / DataWriter / DataReader with the fastddsgen
// types of idl/bolter.idl, the project's topic names, commands written from the state reader's
// listener. The XML default profile (FASTRTPS_DEFAULT_PROFILES_FILE) is loaded, as the project
// does, so both run on the same transports. No project code.
#include <bolter_gen/fast/bolterPubSubTypes.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>
#include <string>
#include <thread>

#include "loop_core.hpp"

namespace bolter::bench::loop {

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

template <class T>
T* check(T* p, const char* what) {
  if (p == nullptr) throw std::runtime_error(std::string("Fast DDS: cannot create ") + what);
  return p;
}

// The project's hot-path QoS (keep-last 1, volatile, best-effort or reliable) with the policies
// its Fast backend sets on every endpoint: 100 ms max blocking, 64 instances, data-sharing off.
template <class Qos>
void apply(Qos& q, const Config& cfg) {
  q.reliability().kind =
      cfg.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 100'000'000);
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  constexpr std::int32_t kMaxInstances = 64;
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = 1;
  q.resource_limits().max_samples = kMaxInstances;
  q.resource_limits().allocated_samples = 1;
  q.data_sharing().off();
}

std::string state_topic(int joint) { return "bolter/joint_state/" + std::to_string(joint); }

// One participant with a publisher and a subscriber, and the two types registered.
class Node {
 public:
  explicit Node(int domain) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    f->load_profiles();  // without it the XML default profile is silently ignored
    participant_ =
        check(f->create_participant(domain, f->get_default_participant_qos()), "participant");
    fdds::TypeSupport st(new bolter::msg::JointStatePubSubType());
    st.register_type(participant_);
    state_type_ = st.get_type_name();
    fdds::TypeSupport ct(new bolter::msg::ValveCommandPubSubType());
    ct.register_type(participant_);
    command_type_ = ct.get_type_name();
    pub_ = check(participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT), "publisher");
    sub_ = check(participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT), "subscriber");
  }
  ~Node() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  fdds::DataWriter* writer(const std::string& topic, const std::string& type, const Config& cfg) {
    auto* t = check(participant_->create_topic(topic, type, fdds::TOPIC_QOS_DEFAULT), "topic");
    fdds::DataWriterQos q = pub_->get_default_datawriter_qos();
    apply(q, cfg);
    return check(pub_->create_datawriter(t, q), "data writer");
  }
  fdds::DataReader* reader(const std::string& topic, const std::string& type, const Config& cfg,
                           fdds::DataReaderListener* l) {
    auto* t = check(participant_->create_topic(topic, type, fdds::TOPIC_QOS_DEFAULT), "topic");
    fdds::DataReaderQos q = sub_->get_default_datareader_qos();
    apply(q, cfg);
    return check(sub_->create_datareader(t, q, l, fdds::StatusMask::data_available()),
                 "data reader");
  }
  const std::string& state_type() const { return state_type_; }
  const std::string& command_type() const { return command_type_; }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* pub_ = nullptr;
  fdds::Subscriber* sub_ = nullptr;
  std::string state_type_, command_type_;
};

class FastPlant final : public PlantTransport, public fdds::DataReaderListener {
 public:
  FastPlant(const Config& cfg, Plant& plant) : plant_(plant), node_(cfg.domain) {
    for (int j = 1; j <= kJoints; ++j) {
      const auto i = static_cast<std::size_t>(j - 1);
      writers_[i] = node_.writer(state_topic(j), node_.state_type(), cfg);
      out_[i].joint(static_cast<std::uint8_t>(j));
    }
    reader_ = node_.reader("bolter/valve_command", node_.command_type(), cfg, this);
  }
  ~FastPlant() override { reader_->set_listener(nullptr); }

  bool matched() override {
    fdds::SubscriptionMatchedStatus sm;
    reader_->get_subscription_matched_status(sm);
    if (sm.current_count < kJoints) return false;
    for (auto* w : writers_) {
      fdds::PublicationMatchedStatus pm;
      w->get_publication_matched_status(pm);
      if (pm.current_count < 1) return false;
    }
    return true;
  }

  void publish(std::uint64_t tick, const std::array<double, kJoints>& q) override {
    for (std::size_t j = 0; j < kJoints; ++j) {
      out_[j].header().seq(tick + 1);
      out_[j].header().tick(tick);
      out_[j].position(q[j]);
      writers_[j]->write(&out_[j]);
    }
  }

  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&in_, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) plant_.on_command(in_.joint(), in_.state_tick(), in_.spool_command());
  }

 private:
  Plant& plant_;
  Node node_;
  std::array<fdds::DataWriter*, kJoints> writers_{};
  fdds::DataReader* reader_ = nullptr;
  std::array<bolter::msg::JointState, kJoints> out_{};
  bolter::msg::ValveCommand in_;
};

class FastController final : public fdds::DataReaderListener {
 public:
  explicit FastController(const Config& cfg) : node_(cfg.domain), joint_(cfg.joint) {
    writer_ = node_.writer("bolter/valve_command", node_.command_type(), cfg);
    out_.joint(static_cast<std::uint8_t>(cfg.joint));
    reader_ = node_.reader(state_topic(cfg.joint), node_.state_type(), cfg, this);
  }
  ~FastController() override { reader_->set_listener(nullptr); }
  FastController(const FastController&) = delete;
  FastController& operator=(const FastController&) = delete;

  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&in_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto k = in_.header().tick();
      out_.header().seq(k + 1);
      out_.header().tick(k);
      out_.state_tick(k);
      out_.spool_command(controller_command(joint_, in_.position()));
      writer_->write(&out_);
    }
  }

 private:
  Node node_;
  int joint_;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  bolter::msg::JointState in_;
  bolter::msg::ValveCommand out_;
};

}  // namespace

std::unique_ptr<PlantTransport> make_fast_plant(const Config& cfg, Plant& plant) {
  return std::make_unique<FastPlant>(cfg, plant);
}

void run_fast_controller(const Config& cfg, const std::function<bool()>& stop) {
  FastController c(cfg);
  while (!stop()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

}  // namespace bolter::bench::loop
