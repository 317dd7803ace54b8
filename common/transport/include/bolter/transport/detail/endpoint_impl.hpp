// Internal: the vendor-neutral interface the backends implement. Not for direct use; see
// participant.hpp. No vendor header may ever be included from here.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <bolter/msgs.hpp>
#include <bolter/transport/catalogue.hpp>
#include <bolter/transport/qos.hpp>
#include <bolter/transport/status.hpp>

namespace bolter::transport {

// What the middleware tells about a raw sample besides its bytes (RawReader::take).
struct RawSampleInfo {
  std::array<std::uint8_t, 16> writer_guid{};  // RTPS GUID of the writer (prefix + entity id)
  std::int64_t source_timestamp_ns = 0;        // the writer's CLOCK_REALTIME at write
};

// Called with a raw sample's bytes (XCDR1 with the encapsulation header, valid during the call
// only) and what the middleware tells about it.
using RawSampleCallback = std::function<void(std::span<const std::byte>, const RawSampleInfo&)>;

}  // namespace bolter::transport

namespace bolter::transport::detail {

// Type-erased operations on one generated message class (see type_support.cpp). Samples are
// passed as void* pointing at the fastddsgen class named by type_name.
struct TypeSupport {
  const char* type_name;  // "bolter::msg::JointState"
  const char* c_name;     // idlc's name, "bolter_msg_JointState"
  bool keyed;
  void* (*create)();
  void (*destroy)(void*);
  // Throws Error naming the first bounded sequence longer than its IDL bound (fastddsgen 2.3's
  // serializers do not check bounds; Cyclone rejects such samples).
  void (*check_bounds)(const void* sample);
  // XCDR1 little-endian with the 4-byte encapsulation header; padding bytes are zero, so equal
  // samples give equal bytes. Throws Error if the sample does not fit its IDL bounds.
  void (*serialize)(const void* sample, std::vector<std::byte>& out);
  // Reads a full sample (with header, either endianness); false if the bytes are malformed.
  bool (*deserialize)(const std::byte* data, std::size_t size, void* sample);
};

template <class T>
const TypeSupport& type_support();  // specialised (in type_support.cpp) for every IDL struct
#define BOLTER_TRANSPORT_DECLARE_TYPE_SUPPORT_(scope, name, c_name) \
  template <>                                                       \
  const TypeSupport& type_support<::scope::name>();
BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_TRANSPORT_DECLARE_TYPE_SUPPORT_)
#undef BOLTER_TRANSPORT_DECLARE_TYPE_SUPPORT_
const TypeSupport* find_type_support(std::string_view type_name);

class EndpointImpl {
 public:
  virtual ~EndpointImpl() = default;
  virtual EndpointStatus status() const = 0;
  virtual bool wait_for_matched(int count, std::chrono::nanoseconds timeout) = 0;
  const TopicInfo& topic() const { return topic_; }
  const QosProfile& qos() const { return qos_; }
  const TypeSupport& type() const { return *type_; }

 protected:
  EndpointImpl(TopicInfo topic, QosProfile qos, const TypeSupport& type)
      : topic_(std::move(topic)), qos_(std::move(qos)), type_(&type) {}

 private:
  TopicInfo topic_;
  QosProfile qos_;
  const TypeSupport* type_;
};

class WriterImpl : public EndpointImpl {
 public:
  using EndpointImpl::EndpointImpl;
  virtual void write(const void* sample) = 0;
  virtual void write_serialized(const std::byte* data, std::size_t size) = 0;
  virtual bool wait_for_acks(std::chrono::nanoseconds timeout) = 0;
  // A batching writer's samples since the last flush to the network (EndpointOptions::batch).
  virtual void flush() {}
};

// Called with each valid sample (a pointer to the type's class) from a middleware thread.
using SampleCallback = std::function<void(const void* sample)>;

class ReaderImpl : public EndpointImpl {
 public:
  using EndpointImpl::EndpointImpl;
  // Next valid sample into *sample; false when none is waiting.
  virtual bool take(void* sample) = 0;
  // `info`, when not null, receives the writer's GUID and source time stamp (recorders).
  virtual bool take_serialized(std::vector<std::byte>& out, RawSampleInfo* info) = 0;
  // Calls each(bytes, info) for up to `max` valid samples waiting; the bytes are valid during
  // the call only. Returns how many. Backends that can hand out many samples per middleware
  // call without copying override this (Cyclone); the default takes them one by one.
  using RawVisitor = RawSampleCallback;
  virtual std::size_t take_serialized_each(std::size_t max, const RawVisitor& each) {
    thread_local std::vector<std::byte> bytes;
    RawSampleInfo info;
    std::size_t n = 0;
    while (n < max && take_serialized(bytes, &info)) {
      each(bytes, info);
      ++n;
    }
    return n;
  }
  // True as soon as a sample is waiting (false on timeout).
  virtual bool wait_for_data(std::chrono::nanoseconds timeout) = 0;
};

struct EndpointRequest {
  TopicInfo topic;
  QosProfile qos;
  const TypeSupport* type;
  StatusCallback on_status;
  SampleCallback on_sample;  // readers only; empty = poll with take()
  // Raw readers only, instead of on_sample: every valid sample's bytes from a middleware thread.
  RawSampleCallback on_raw_sample{};
  bool batch = false;  // writers only: EndpointOptions::batch
};

class ParticipantImpl {
 public:
  virtual ~ParticipantImpl() = default;
  virtual std::shared_ptr<WriterImpl> create_writer(const EndpointRequest& request) = 0;
  virtual std::shared_ptr<ReaderImpl> create_reader(const EndpointRequest& request) = 0;
};

}  // namespace bolter::transport::detail
