// Fast DDS backend: the fastddsgen PubSubTypes on a DomainParticipant built from the XML
// profiles (FASTRTPS_DEFAULT_PROFILES_FILE or the given file), every endpoint QoS set
// explicitly, data-sharing off (no /dev/shm segments; the loopback profile is UDP only).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <bolter_gen/fast/bolterPubSubTypes.h>
#include <bolter/transport/cdr.hpp>

#include <array>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <span>
#include <sstream>
#include <string>

#include "backends.hpp"
#include "status_tracker.hpp"

namespace bolter::transport::detail {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// fastddsgen's PubSubType with its deserializer replaced by the one checked decoder (cdr.hpp):
// the generated code would resize a sequence to a length read off the wire before reading it.
template <class T, class Generated>
class CheckedPubSubType : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(payload->data),
                                           payload->length);
    if (!decode_cdr(bytes, *static_cast<T*>(data))) return false;
    payload->encapsulation = std::to_integer<int>(bytes[1]) == 1 ? CDR_LE : CDR_BE;
    return true;
  }
};

dds::TopicDataType* make_pubsub_type(std::string_view type_name) {
#define BOLTER_FAST_PUBSUB_(scope, name, c_name)                 \
  if (type_name == msgs::StructTraits<::scope::name>::kTypeName) \
    return new CheckedPubSubType<::scope::name, ::scope::name##PubSubType>();
  BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_FAST_PUBSUB_)
#undef BOLTER_FAST_PUBSUB_
  return nullptr;
}

std::string fast_policy_name(dds::QosPolicyId_t id) {
  switch (id) {
    case dds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    case dds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID:
      return "TYPE_CONSISTENCY";
    default:
      return standard_policy_name(static_cast<unsigned>(id));
  }
}

eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds ns) {
  const auto sec = std::chrono::duration_cast<std::chrono::seconds>(ns);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(sec.count()),
                                        static_cast<uint32_t>((ns - sec).count()));
}

// Sets every policy the profile covers, plus explicit resource limits (Fast's defaults allow
// only 10 instances, fewer than there are services sending heartbeats).
template <class EndpointQos>
void apply(const QosProfile& p, EndpointQos& q) {
  constexpr int32_t kMaxInstances = 64;
  constexpr int32_t kKeepAllPerInstance = 1000;
  q.reliability().kind = p.reliability == Reliability::kReliable ? dds::RELIABLE_RELIABILITY_QOS
                                                                 : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = to_duration(std::chrono::milliseconds(100));
  q.durability().kind = p.durability == Durability::kTransientLocal
                            ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind =
      p.history == History::kKeepLast ? dds::KEEP_LAST_HISTORY_QOS : dds::KEEP_ALL_HISTORY_QOS;
  q.history().depth = p.depth;
  q.deadline().period = p.deadline ? to_duration(*p.deadline) : eprosima::fastrtps::c_TimeInfinite;
  const int32_t per_instance = p.history == History::kKeepLast ? p.depth : kKeepAllPerInstance;
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = per_instance;
  q.resource_limits().max_samples = kMaxInstances * per_instance;
  q.resource_limits().allocated_samples = std::min(per_instance, 100);
  q.data_sharing().off();
}

// The participant QoS of a given XML file: its participant profile marked
// is_default_profile="true". (load_XML_profiles_file alone does not change the factory's
// default participant QoS, so the file would otherwise be silently ignored.)
dds::DomainParticipantQos qos_from_file(dds::DomainParticipantFactory* factory,
                                        const std::string& file) {
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK)
    throw Error("Fast DDS rejected configuration file '" + file +
                "' (see Fast DDS's messages above)");
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  static const std::regex element(R"re(<participant\b([^>]*)>)re");
  static const std::regex is_default(R"re(\bis_default_profile\s*=\s*"true")re");
  static const std::regex name(R"re(\bprofile_name\s*=\s*"([^"]*)")re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), element);
       it != std::sregex_iterator(); ++it) {
    const std::string attributes = (*it)[1];
    std::smatch m;
    if (std::regex_search(attributes, is_default) && std::regex_search(attributes, m, name)) {
      dds::DomainParticipantQos qos;
      if (factory->get_participant_qos_from_profile(m[1], qos) != ReturnCode_t::RETCODE_OK)
        throw Error("Fast DDS configuration file '" + file + "': cannot use participant profile '" +
                    m[1].str() + "'");
      return qos;
    }
  }
  throw Error("Fast DDS configuration file '" + file +
              "' has no participant profile with is_default_profile=\"true\"");
}

class FastParticipant;

class FastWriter final : public WriterImpl, private dds::DataWriterListener {
 public:
  FastWriter(std::shared_ptr<FastParticipant> participant, const EndpointRequest& r,
             dds::Publisher* publisher, dds::Topic* topic)
      : WriterImpl(r.topic, r.qos, *r.type),
        participant_(std::move(participant)),
        publisher_(publisher),
        tracker_(r.on_status),
        scratch_(r.type->create(), r.type->destroy) {
    dds::DataWriterQos qos = publisher->get_default_datawriter_qos();
    apply(r.qos, qos);
    // Heartbeat every 100 ms (Fast's default is 3 s; Cyclone's is 100 ms): readers then
    // acknowledge, and recover lost samples, within a tenth of a second.
    qos.reliable_writer_qos().times.heartbeatPeriod = to_duration(std::chrono::milliseconds(100));
    writer_ = publisher->create_datawriter(topic, qos, this, dds::StatusMask::all());
    if (writer_ == nullptr) throw Error("Fast DDS: cannot create writer on '" + r.topic.name + "'");
  }
  ~FastWriter() override {
    writer_->set_listener(nullptr);
    publisher_->delete_datawriter(writer_);
  }

  EndpointStatus status() const override { return tracker_.snapshot(); }
  bool wait_for_matched(int count, std::chrono::nanoseconds timeout) override {
    return tracker_.wait_for_matched(count, timeout);
  }

  void write(const void* sample) override {
    type().check_bounds(sample);
    const ReturnCode_t rc = writer_->write(const_cast<void*>(sample), dds::HANDLE_NIL);
    if (rc == ReturnCode_t::RETCODE_TIMEOUT)
      throw WriteTimeout("Fast DDS: write on '" + topic().name +
                         "' timed out: the writer's history is full of unacknowledged samples");
    if (rc != ReturnCode_t::RETCODE_OK)
      throw Error("Fast DDS: write on '" + topic().name + "' failed");
  }

  // Fast DDS only writes typed samples: decode into a scratch sample first.
  void write_serialized(const std::byte* data, std::size_t size) override {
    std::lock_guard lock(scratch_mutex_);
    if (!type().deserialize(data, size, scratch_.get()))
      throw Error("raw sample for '" + topic().name + "' is not valid CDR of " + topic().type_name);
    write(scratch_.get());
  }

  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    return writer_->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode_t::RETCODE_OK;
  }

 private:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    tracker_.matched(s.current_count);
  }
  void on_offered_deadline_missed(dds::DataWriter*,
                                  const dds::OfferedDeadlineMissedStatus& s) override {
    tracker_.deadline_missed(static_cast<std::uint64_t>(s.total_count));
  }
  void on_offered_incompatible_qos(dds::DataWriter*,
                                   const dds::OfferedIncompatibleQosStatus& s) override {
    tracker_.incompatible_qos(static_cast<std::uint64_t>(s.total_count),
                              fast_policy_name(s.last_policy_id));
  }

  std::shared_ptr<FastParticipant> participant_;
  dds::Publisher* publisher_;
  StatusTracker tracker_;
  std::mutex scratch_mutex_;
  std::unique_ptr<void, void (*)(void*)> scratch_;
  dds::DataWriter* writer_ = nullptr;
};

class FastReader final : public ReaderImpl, private dds::DataReaderListener {
 public:
  FastReader(std::shared_ptr<FastParticipant> participant, const EndpointRequest& r,
             dds::Subscriber* subscriber, dds::Topic* topic)
      : ReaderImpl(r.topic, r.qos, *r.type),
        participant_(std::move(participant)),
        subscriber_(subscriber),
        tracker_(r.on_status),
        on_sample_(r.on_sample),
        on_raw_sample_(r.on_raw_sample),
        scratch_(r.type->create(), r.type->destroy) {
    dds::DataReaderQos qos = subscriber->get_default_datareader_qos();
    apply(r.qos, qos);
    reader_ = subscriber->create_datareader(topic, qos, this, dds::StatusMask::all());
    if (reader_ == nullptr) throw Error("Fast DDS: cannot create reader on '" + r.topic.name + "'");
    on_data_available(reader_);  // anything that arrived before reader_ was set
  }
  ~FastReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }

  EndpointStatus status() const override { return tracker_.snapshot(); }
  bool wait_for_matched(int count, std::chrono::nanoseconds timeout) override {
    return tracker_.wait_for_matched(count, timeout);
  }
  bool wait_for_data(std::chrono::nanoseconds timeout) override {
    return tracker_.wait_for_data(timeout);
  }

  bool take(void* sample) override {
    tracker_.clear_pending();
    const bool got = take_next(reader_, sample);
    if (got) tracker_.found_sample();
    return got;
  }

  bool take_serialized(std::vector<std::byte>& out, RawSampleInfo* info) override {
    std::lock_guard lock(scratch_mutex_);
    tracker_.clear_pending();
    dds::SampleInfo si;
    if (!take_next(reader_, scratch_.get(), &si)) return false;
    tracker_.found_sample();
    type().serialize(scratch_.get(), out);
    if (info != nullptr) *info = raw_info(si);
    return true;
  }

 private:
  static RawSampleInfo raw_info(const dds::SampleInfo& si) {
    RawSampleInfo info;
    const auto& guid = si.sample_identity.writer_guid();
    std::memcpy(info.writer_guid.data(), guid.guidPrefix.value, 12);
    std::memcpy(info.writer_guid.data() + 12, guid.entityId.value, 4);
    info.source_timestamp_ns = static_cast<std::int64_t>(si.source_timestamp.to_ns());
    return info;
  }

  static bool take_next(dds::DataReader* reader, void* sample, dds::SampleInfo* out = nullptr) {
    dds::SampleInfo info;
    while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) {  // skip dispose/unregister notifications
        if (out != nullptr) *out = info;
        return true;
      }
    return false;
  }

  void on_data_available(dds::DataReader* reader) override {
    if (on_raw_sample_) {  // Fast DDS hands out typed samples only: serialise each again
      std::lock_guard lock(scratch_mutex_);
      thread_local std::vector<std::byte> bytes;
      dds::SampleInfo si;
      while (take_next(reader, scratch_.get(), &si)) {
        type().serialize(scratch_.get(), bytes);
        on_raw_sample_(bytes, raw_info(si));
      }
      return;
    }
    if (!on_sample_) {
      tracker_.data_available();
      return;
    }
    std::lock_guard lock(scratch_mutex_);
    while (take_next(reader, scratch_.get())) on_sample_(scratch_.get());
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    tracker_.matched(s.current_count);
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const dds::RequestedDeadlineMissedStatus& s) override {
    tracker_.deadline_missed(static_cast<std::uint64_t>(s.total_count));
  }
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& s) override {
    tracker_.incompatible_qos(static_cast<std::uint64_t>(s.total_count),
                              fast_policy_name(s.last_policy_id));
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
    tracker_.sample_lost(static_cast<std::uint64_t>(s.total_count));
  }

  std::shared_ptr<FastParticipant> participant_;
  dds::Subscriber* subscriber_;
  StatusTracker tracker_;
  SampleCallback on_sample_;
  RawSampleCallback on_raw_sample_;
  std::mutex scratch_mutex_;
  std::unique_ptr<void, void (*)(void*)> scratch_;
  dds::DataReader* reader_ = nullptr;
};

class FastParticipant final : public ParticipantImpl,
                              public std::enable_shared_from_this<FastParticipant> {
 public:
  explicit FastParticipant(const BackendOptions& o) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // The default XML (FASTRTPS_DEFAULT_PROFILES_FILE) must be loaded before the default
    // participant QoS is read, or the participant silently uses the builtin transports.
    // load_profiles() reports success even when that file is missing or malformed (and then
    // runs on every interface with shared memory), so load it explicitly to see the error.
    if (factory->load_profiles() != ReturnCode_t::RETCODE_OK)
      throw Error("Fast DDS could not load its default XML profiles (see its messages above)");
    if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env && *env) {
      if (factory->load_XML_profiles_file(env) != ReturnCode_t::RETCODE_OK)
        throw Error(std::string("Fast DDS rejected FASTRTPS_DEFAULT_PROFILES_FILE='") + env +
                    "' (see Fast DDS's messages above)");
    }
    dds::DomainParticipantQos qos = factory->get_default_participant_qos();
    if (!o.config_file.empty()) qos = qos_from_file(factory, o.config_file);
    qos.name(o.name);
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain), qos, nullptr,
                                               dds::StatusMask::none());
    if (participant_ == nullptr)
      throw Error("Fast DDS: cannot create a participant in domain " + std::to_string(o.domain));
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      participant_->delete_contained_entities();
      factory->delete_participant(participant_);
      throw Error("Fast DDS: cannot create publisher/subscriber");
    }
  }
  ~FastParticipant() override {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  std::shared_ptr<WriterImpl> create_writer(const EndpointRequest& r) override {
    return std::make_shared<FastWriter>(shared_from_this(), r, publisher_, topic(r));
  }
  std::shared_ptr<ReaderImpl> create_reader(const EndpointRequest& r) override {
    return std::make_shared<FastReader>(shared_from_this(), r, subscriber_, topic(r));
  }

 private:
  dds::Topic* topic(const EndpointRequest& r) {
    std::lock_guard lock(mutex_);
    if (auto it = topics_.find(r.topic.name); it != topics_.end()) return it->second;
    if (participant_->find_type(r.topic.type_name).empty()) {
      dds::TopicDataType* pubsub = make_pubsub_type(r.topic.type_name);
      if (pubsub == nullptr) throw Error("Fast DDS: no type support for " + r.topic.type_name);
      dds::TypeSupport support(pubsub);
      if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK)
        throw Error("Fast DDS: cannot register type " + r.topic.type_name);
    }
    dds::Topic* t =
        participant_->create_topic(r.topic.name, r.topic.type_name, dds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) throw Error("Fast DDS: cannot create topic '" + r.topic.name + "'");
    topics_[r.topic.name] = t;
    return t;
  }

  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, dds::Topic*> topics_;
};

}  // namespace

std::shared_ptr<ParticipantImpl> make_fast_participant(const BackendOptions& options) {
  return std::make_shared<FastParticipant>(options);
}

}  // namespace bolter::transport::detail

#if defined(BOLTER_ASAN)
// Debian's libfastrtps 2.9 deletes its statistics readers (StatisticsReaderImpl, 64 bytes)
// through RTPSReader* with a sized delete of 56 bytes, which ASan reports as
// new-delete-type-mismatch in every process that deletes a Fast DDS participant. The bug is
// inside the library (not built with ASan), so only that one check is turned off, for every
// program linking the transport; all other ASan checks stay on and ASAN_OPTIONS still applies.
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif
