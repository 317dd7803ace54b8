// Typed publish/subscribe over either DDS vendor.
//
//   auto p = Participant::create({.vendor = Vendor::kCyclone, .name = "plant"});
//   auto w = p.create_writer<bolter::msg::JointState>("bolter/joint_state");   // profile "control"
//   auto r = p.create_reader<bolter::msg::ValveCommand>("bolter/valve_command",
//              {.on_sample = [&](const bolter::msg::ValveCommand& c) { ... }});
//   w.wait_for_matched(1, 2s);
//   w.write(state);
//
// Topics must be in the catalogue (catalogue.hpp) or in ParticipantOptions::extra_topics (or be
// an arm's copy of a per-arm one, "bolter/left/goal"), with the type the catalogue names;
// anything else throws Error. A participant of an arm (ParticipantOptions::arm) names per-arm
// topics as that arm does: its create_writer("bolter/goal") writes "bolter/left/goal". Writers and
// readers keep their participant alive; destroying the last handle deletes the DDS entities.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <bolter/msgs.hpp>
#include <bolter/transport/catalogue.hpp>
#include <bolter/transport/detail/endpoint_impl.hpp>
#include <bolter/transport/error.hpp>
#include <bolter/transport/fault_injection.hpp>
#include <bolter/transport/qos.hpp>
#include <bolter/transport/status.hpp>
#include <bolter/transport/vendor.hpp>

namespace bolter::transport {

struct ParticipantOptions {
  std::optional<Vendor> vendor{};  // nullopt = default_vendor() (BOLTER_DDS_VENDOR)
  std::optional<int> domain{};     // nullopt = default_domain() (BOLTER_DDS_DOMAIN)
  std::string name = "bolter";     // participant name shown by DDS tools
  // Vendor configuration file (Fast DDS XML profiles / Cyclone XML). Empty = the vendor's
  // environment (FASTRTPS_DEFAULT_PROFILES_FILE / CYCLONEDDS_URI). A missing or rejected file
  // throws Error.
  std::string config_file{};
  // Topics beyond the catalogue (tests, benchmarks); each names an IDL type and a profile.
  std::vector<TopicInfo> extra_topics{};
  // The boom this participant belongs to (catalogue.hpp, arm_topic()); empty: a one-boom
  // machine, or a process that addresses every arm's topics by their full names.
  std::string arm{};
};

// Per-endpoint options. qos, when set, replaces the profile entirely.
struct EndpointOptions {
  std::string profile{};  // empty = the topic's default profile
  std::optional<QosProfile> qos{};
  StatusCallback on_status{};
  // Writers: the samples written wait until flush() and then leave together, one datagram per
  // reader for what fits in one (Cyclone's write batching); without it each sample is sent as
  // it is written. On Fast DDS every sample is sent as written (flush() does nothing). For a
  // writer of several instances whose readers want them together (the view topics).
  bool batch = false;
};
using WriterOptions = EndpointOptions;

template <class T>
struct ReaderOptions {
  std::string profile{};  // empty = the topic's default profile
  std::optional<QosProfile> qos{};
  StatusCallback on_status{};
  // Listener-driven delivery: called for every valid sample from a middleware thread as soon
  // as it arrives (the reader's queue is drained before returning). It may write to other
  // writers; it must not block or destroy this reader. The sample is only valid during the
  // call (copy what you keep). Empty = poll with take()/take_all().
  std::function<void(const T&)> on_sample{};
};

struct RawReaderOptions {
  std::string profile{};  // empty = the topic's default profile
  std::optional<QosProfile> qos{};
  StatusCallback on_status{};
  // Listener-driven delivery, as ReaderOptions::on_sample: called with every valid sample's
  // bytes and info from a middleware thread as soon as it arrives (the bytes are valid during
  // the call only, without a copy on Cyclone). It may write to other writers; it must not block
  // or destroy this reader. Empty = poll with take()/take_each().
  RawSampleCallback on_sample{};
};

// Methods shared by writers and readers.
template <class Impl>
class Endpoint {
 public:
  const std::string& topic() const { return impl_->topic().name; }
  const QosProfile& qos() const { return impl_->qos(); }
  EndpointStatus status() const { return impl_->status(); }
  // True once at least `count` remote endpoints are matched; false on timeout. This is this
  // side's view: across vendors the remote side may accept the match up to ~1 s later, and
  // volatile samples written before that are lost (see README.md).
  bool wait_for_matched(int count, std::chrono::nanoseconds timeout) const {
    return impl_->wait_for_matched(count, timeout);
  }
  explicit operator bool() const { return impl_ != nullptr; }

 protected:
  Endpoint() = default;
  explicit Endpoint(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

template <msgs::Message T>
class Writer : public Endpoint<detail::WriterImpl> {
 public:
  Writer() = default;
  // Throws Error if the vendor refuses the sample (e.g. a sequence longer than its bound), and
  // WriteTimeout when a keep-all writer's history stayed full (error.hpp).
  void write(const T& sample) { impl_->write(&sample); }
  // Reliable writers: true once every matched reader acknowledged everything written.
  bool wait_for_acks(std::chrono::nanoseconds timeout) { return impl_->wait_for_acks(timeout); }
  // A batching writer (EndpointOptions::batch): sends what was written since the last flush.
  void flush() { impl_->flush(); }

 private:
  friend class Participant;
  explicit Writer(std::shared_ptr<detail::WriterImpl> impl) : Endpoint(std::move(impl)) {}
};

template <msgs::Message T>
class Reader : public Endpoint<detail::ReaderImpl> {
 public:
  Reader() = default;
  // Takes the next valid sample; false when none is waiting.
  bool take(T& sample) { return impl_->take(&sample); }
  // Takes every waiting sample, calling f(const T&) for each; returns how many.
  template <class F>
  std::size_t take_all(F&& f) {
    std::size_t n = 0;
    for (T sample; impl_->take(&sample); ++n) f(static_cast<const T&>(sample));
    return n;
  }
  // True as soon as a sample is waiting; false on timeout. (Not with on_sample.)
  bool wait_for_data(std::chrono::nanoseconds timeout) { return impl_->wait_for_data(timeout); }

 private:
  friend class Participant;
  explicit Reader(std::shared_ptr<detail::ReaderImpl> impl) : Endpoint(std::move(impl)) {}
};

// Untyped endpoints for any registered type, by topic: serialized bytes in and out (XCDR1 with
// the 4-byte encapsulation header, exactly what goes on the wire). For recorders and replay.
class RawWriter : public Endpoint<detail::WriterImpl> {
 public:
  RawWriter() = default;
  void write(std::span<const std::byte> cdr) { impl_->write_serialized(cdr.data(), cdr.size()); }
  bool wait_for_acks(std::chrono::nanoseconds timeout) { return impl_->wait_for_acks(timeout); }
  void flush() { impl_->flush(); }  // a batching writer's (EndpointOptions::batch)
  const std::string& type_name() const { return impl_->topic().type_name; }

 private:
  friend class Participant;
  explicit RawWriter(std::shared_ptr<detail::WriterImpl> impl) : Endpoint(std::move(impl)) {}
};

class RawReader : public Endpoint<detail::ReaderImpl> {
 public:
  RawReader() = default;
  bool take(std::vector<std::byte>& cdr) { return impl_->take_serialized(cdr, nullptr); }
  // The same, with the writer's identity and source time stamp.
  bool take(std::vector<std::byte>& cdr, RawSampleInfo& info) {
    return impl_->take_serialized(cdr, &info);
  }
  // Calls each(std::span<const std::byte> cdr, const RawSampleInfo&) for every sample waiting
  // (at most `max`), without a copy on Cyclone: the bytes are valid during the call only.
  // Returns how many. For recorders: one middleware call per batch, not per sample.
  template <class F>
  std::size_t take_each(F&& each, std::size_t max = SIZE_MAX) {
    return impl_->take_serialized_each(max, std::forward<F>(each));
  }
  bool wait_for_data(std::chrono::nanoseconds timeout) { return impl_->wait_for_data(timeout); }
  const std::string& type_name() const { return impl_->topic().type_name; }

 private:
  friend class Participant;
  explicit RawReader(std::shared_ptr<detail::ReaderImpl> impl) : Endpoint(std::move(impl)) {}
};

class Participant {
 public:
  // Creates the DDS participant; throws Error (naming the problem) on a bad vendor, domain or
  // configuration file.
  static Participant create(const ParticipantOptions& options = {});

  Vendor vendor() const { return vendor_; }
  int domain() const { return domain_; }

  template <msgs::Message T>
  Writer<T> create_writer(std::string_view topic, const WriterOptions& options = {}) {
    detail::EndpointRequest r = request(topic, msgs::type_name<T>(), options.profile, options.qos,
                                        options.on_status, {}, &detail::type_support<T>());
    r.batch = options.batch;
    return Writer<T>(impl_->create_writer(r));
  }
  template <msgs::Message T>
  Writer<T> create_writer(std::string_view topic, std::string_view profile) {
    return create_writer<T>(topic, WriterOptions{.profile = std::string(profile)});
  }

  template <msgs::Message T>
  Reader<T> create_reader(std::string_view topic, const ReaderOptions<T>& options = {}) {
    detail::SampleCallback on_sample;
    if (options.on_sample)
      on_sample = [f = options.on_sample](const void* s) { f(*static_cast<const T*>(s)); };
    return Reader<T>(impl_->create_reader(
        request(topic, msgs::type_name<T>(), options.profile, options.qos, options.on_status,
                std::move(on_sample), &detail::type_support<T>())));
  }
  template <msgs::Message T>
  Reader<T> create_reader(std::string_view topic, std::string_view profile) {
    return create_reader<T>(topic, ReaderOptions<T>{.profile = std::string(profile)});
  }

  // Raw endpoints take their type from the topic's catalogue entry.
  RawWriter create_raw_writer(std::string_view topic, const EndpointOptions& options = {});
  RawReader create_raw_reader(std::string_view topic, const RawReaderOptions& options = {});

  // The topic entry this participant uses for `name` (catalogue or extra_topics, an arm's copy
  // of a per-arm one), under the name it has on the wire; throws Error.
  TopicInfo topic_info(std::string_view name) const;
  const std::string& arm() const { return arm_; }

 private:
  Participant() = default;
  // Resolves topic, type and QoS, throwing Error on an unknown topic, a type other than the
  // topic's, or an unknown profile.
  detail::EndpointRequest request(std::string_view topic, std::string_view type_name,
                                  const std::string& profile, const std::optional<QosProfile>& qos,
                                  StatusCallback on_status, detail::SampleCallback on_sample,
                                  const detail::TypeSupport* type) const;

  std::shared_ptr<detail::ParticipantImpl> impl_;
  Vendor vendor_ = Vendor::kCyclone;
  int domain_ = 0;
  std::vector<TopicInfo> extra_topics_;
  std::string arm_;
  std::vector<DropRule> drop_rules_;  // BOLTER_FAULT_DROP (fault_injection.hpp), usually none
};

}  // namespace bolter::transport
