// Cyclone DDS backend. It moves exactly the bytes the fastddsgen classes serialize to (XCDR1
// via Fast CDR): topics are made from idlc's descriptors (same type name, same keys), samples go
// in with dds_writecdr and come out with dds_takecdr. So no per-type code exists here, and the
// wire bytes are the same as the Fast DDS backend's.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <unistd.h>

#include <bolter_gen/cyclone/bolter.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <unordered_map>

#include "backends.hpp"
#include "status_tracker.hpp"
#include "type_support_internal.hpp"

namespace bolter::transport::detail {
namespace {

std::string rc_text(dds_return_t rc) { return dds_strretcode(rc); }

const dds_topic_descriptor_t* descriptor(std::string_view type_name) {
#define BOLTER_CYCLONE_DESCRIPTOR_(scope, name, c_name) \
  if (type_name == msgs::StructTraits<::scope::name>::kTypeName) return &c_name##_desc;
  BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_CYCLONE_DESCRIPTOR_)
#undef BOLTER_CYCLONE_DESCRIPTOR_
  return nullptr;
}

std::string cyclone_policy_name(dds_qos_policy_id_t id) {
  switch (id) {
    case DDS_PROPERTY_QOS_POLICY_ID:
      return "PROPERTY";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID:
      return "TYPE_CONSISTENCY";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    default:
      return standard_policy_name(static_cast<unsigned>(id));
  }
}

// RAII for dds_qos_t / dds_listener_t.
struct Qos {
  dds_qos_t* q = dds_create_qos();
  ~Qos() { dds_delete_qos(q); }
};
struct Listener {
  dds_listener_t* l;
  explicit Listener(void* arg) : l(dds_create_listener(arg)) {}
  ~Listener() { dds_delete_listener(l); }
};

void apply(const QosProfile& p, dds_qos_t* q) {
  dds_qset_reliability(q,
                       p.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                               : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(q, p.durability == Durability::kTransientLocal
                             ? DDS_DURABILITY_TRANSIENT_LOCAL
                             : DDS_DURABILITY_VOLATILE);
  dds_qset_history(
      q, p.history == History::kKeepLast ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL, p.depth);
  // Cyclone serves late joiners from the durability-service history (default keep-last 1),
  // not from the writer history: give it the profile's history.
  if (p.durability == Durability::kTransientLocal)
    dds_qset_durability_service(
        q, 0, p.history == History::kKeepLast ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL,
        p.depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_deadline(q,
                    p.deadline ? static_cast<dds_duration_t>(p.deadline->count()) : DDS_INFINITY);
  // XCDR1 only: it is what Fast CDR writes, and it keeps the writer's sertype the topic's.
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  // Do not dispose instances when a writer goes away: Fast DDS 2.9 mishandles Cyclone's
  // key-only dispose messages. Liveliness is modelled in data.
  dds_qset_writer_data_lifecycle(q, false);
}

// One Cyclone domain per domain id per process, shared by this process's participants; an
// explicit configuration file creates it (refcounted), otherwise CYCLONEDDS_URI applies.
class DomainRegistry {
 public:
  static void acquire(int domain, const std::string& config_file) {
    std::lock_guard lock(mutex());
    Entry& e = entries()[domain];
    if (e.refs > 0) {
      // One configuration per domain and process: refuse to silently ignore a different one.
      if (e.config_file != config_file)
        throw Error("Cyclone DDS domain " + std::to_string(domain) +
                    " is already in use in this process with configuration '" +
                    (e.config_file.empty() ? "CYCLONEDDS_URI" : e.config_file) +
                    "'; cannot also use '" +
                    (config_file.empty() ? "CYCLONEDDS_URI" : config_file) + "'");
      ++e.refs;
      return;
    }
    if (!config_file.empty()) {
      const std::string uri = "file://" + std::filesystem::absolute(config_file).string();
      const dds_entity_t entity =
          dds_create_domain(static_cast<dds_domainid_t>(domain), uri.c_str());
      if (entity < 0) {
        entries().erase(domain);
        throw Error("Cyclone DDS rejected configuration file '" + config_file + "' (" +
                    rc_text(entity) + "; see Cyclone's messages above)");
      }
      e.entity = entity;
    }
    e.config_file = config_file;
    e.refs = 1;
  }
  static void release(int domain) {
    std::lock_guard lock(mutex());
    auto it = entries().find(domain);
    if (it == entries().end() || --it->second.refs > 0) return;
    if (it->second.entity > 0) dds_delete(it->second.entity);
    entries().erase(it);
  }

 private:
  struct Entry {
    int refs = 0;
    dds_entity_t entity = 0;  // only when created here from a configuration file
    std::string config_file;
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::map<int, Entry>& entries() {
    static std::map<int, Entry> e;
    return e;
  }
};

class CycloneParticipant;

// Reads the serialized bytes of `sd` (header included) without copying.
template <class F>
auto with_bytes(ddsi_serdata* sd, F&& f) {
  const std::size_t size = ddsi_serdata_size(sd);
  ddsrt_iovec_t iov{};
  ddsi_serdata* ref = ddsi_serdata_to_ser_ref(sd, 0, size, &iov);
  struct Unref {  // also when f throws
    ddsi_serdata* ref;
    ddsrt_iovec_t* iov;
    ~Unref() { ddsi_serdata_to_ser_unref(ref, iov); }
  } unref{ref, &iov};
  return f(static_cast<const std::byte*>(iov.iov_base), static_cast<std::size_t>(iov.iov_len));
}

// Cyclone sends a sample straight from its serdata, rounded up to a multiple of 4 bytes (RTPS
// alignment), but from_ser_iov allocates exactly the size given: an unpadded sample (Fast CDR
// does not pad) made the socket read up to 3 bytes past that block (found by ASan in
// transport_roundtrip_cyclone_to_cyclone). So samples are padded to 4 bytes, the padding
// declared in the encapsulation options' low 2 bits (XCDR1) as Cyclone's own serializer does;
// Fast CDR and the WireCheck ignore trailing padding. `cdr` holds at least the 4-byte header.
void pad_to_4(std::vector<std::byte>& cdr) {
  const std::size_t pad = (4 - cdr.size() % 4) % 4;
  if (pad == 0) return;
  cdr.resize(cdr.size() + pad, std::byte{0});
  cdr[3] = (cdr[3] & std::byte{0xfc}) | static_cast<std::byte>(pad);
}

class CycloneWriter final : public WriterImpl {
 public:
  CycloneWriter(std::shared_ptr<CycloneParticipant> participant, const EndpointRequest& r,
                dds_entity_t participant_entity, dds_entity_t topic, const ddsi_sertype* sertype)
      : WriterImpl(r.topic, r.qos, *r.type),
        participant_(std::move(participant)),
        sertype_(sertype),
        tracker_(r.on_status),
        batch_(r.batch) {
    // Cyclone batches writes for every writer of the process or for none (dds_write_set_batch,
    // pushed down to every existing writer, Internal/WriteBatch for later ones). So once a
    // batching writer exists batching is on, and every other writer is flushed after each
    // write (write_serialized): it sends as it did, whoever turned batching on, and a
    // configuration with Internal/WriteBatch cannot hold back its samples either.
    if (batch_) dds_write_set_batch(true);
    Qos qos;
    apply(r.qos, qos.q);
    Listener listener(this);
    dds_lset_publication_matched(
        listener.l, [](dds_entity_t, dds_publication_matched_status_t s, void* self) {
          static_cast<CycloneWriter*>(self)->tracker_.matched(static_cast<int>(s.current_count));
        });
    dds_lset_offered_incompatible_qos(
        listener.l, [](dds_entity_t, dds_offered_incompatible_qos_status_t s, void* self) {
          static_cast<CycloneWriter*>(self)->tracker_.incompatible_qos(
              s.total_count,
              cyclone_policy_name(static_cast<dds_qos_policy_id_t>(s.last_policy_id)));
        });
    dds_lset_offered_deadline_missed(
        listener.l, [](dds_entity_t, dds_offered_deadline_missed_status_t s, void* self) {
          static_cast<CycloneWriter*>(self)->tracker_.deadline_missed(s.total_count);
        });
    writer_ = dds_create_writer(participant_entity, topic, qos.q, listener.l);
    if (writer_ < 0)
      throw Error("Cyclone DDS: cannot create writer on '" + r.topic.name +
                  "': " + rc_text(writer_));
  }
  ~CycloneWriter() override { dds_delete(writer_); }  // waits for running listeners

  EndpointStatus status() const override { return tracker_.snapshot(); }
  bool wait_for_matched(int count, std::chrono::nanoseconds timeout) override {
    return tracker_.wait_for_matched(count, timeout);
  }

  void write(const void* sample) override {
    thread_local std::vector<std::byte> buffer;
    type().serialize(sample, buffer);
    pad_to_4(buffer);  // in place: write_serialized then has nothing to copy
    write_serialized(buffer.data(), buffer.size());
  }

  void write_serialized(const std::byte* data, std::size_t size) override {
    if (size < kEncapsulationSize || data[0] != std::byte{0} || std::to_integer<int>(data[1]) > 1)
      throw Error("raw sample for '" + topic().name +
                  "' does not start with a plain CDR header (00 00 or 00 01)");
    thread_local std::vector<std::byte> padded;
    if (size % 4 != 0) {  // raw bytes from elsewhere (a recording, a Fast writer): pad a copy
      padded.assign(data, data + size);
      pad_to_4(padded);
      data = padded.data();
      size = padded.size();
    }
    ddsrt_iovec_t iov{};
    iov.iov_base = const_cast<std::byte*>(data);
    iov.iov_len = size;
    ddsi_serdata* sd = ddsi_serdata_from_ser_iov(sertype_, SDK_DATA, 1, &iov, size);
    if (sd == nullptr)
      throw Error("Cyclone DDS rejected a sample of " + topic().type_name + " on '" + topic().name +
                  "' (malformed or out-of-bounds CDR)");
    const dds_return_t rc = dds_writecdr(writer_, sd);  // consumes sd's reference
    if (!batch_) dds_write_flush(writer_);  // nothing to send unless batching is on (above)
    if (rc == DDS_RETCODE_TIMEOUT)
      throw WriteTimeout("Cyclone DDS: write on '" + topic().name +
                         "' timed out: the writer's history is full of unacknowledged samples");
    if (rc < 0) throw Error("Cyclone DDS: write on '" + topic().name + "' failed: " + rc_text(rc));
  }

  void flush() override { dds_write_flush(writer_); }

  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    // A batching writer's last samples wait in it until flushed; nothing written could ever be
    // acknowledged then.
    dds_write_flush(writer_);
    return dds_wait_for_acks(writer_, static_cast<dds_duration_t>(timeout.count())) ==
           DDS_RETCODE_OK;
  }

 private:
  std::shared_ptr<CycloneParticipant> participant_;
  const ddsi_sertype* sertype_;
  StatusTracker tracker_;
  bool batch_;
  dds_entity_t writer_ = 0;
};

class CycloneReader final : public ReaderImpl {
 public:
  CycloneReader(std::shared_ptr<CycloneParticipant> participant, const EndpointRequest& r,
                dds_entity_t participant_entity, dds_entity_t topic)
      : ReaderImpl(r.topic, r.qos, *r.type),
        participant_(std::move(participant)),
        tracker_(r.on_status),
        on_sample_(r.on_sample),
        on_raw_sample_(r.on_raw_sample),
        scratch_(r.type->create(), r.type->destroy) {
    Qos qos;
    apply(r.qos, qos.q);
    Listener listener(this);
    dds_lset_data_available(listener.l, [](dds_entity_t reader, void* self) {
      static_cast<CycloneReader*>(self)->on_data_available(reader);
    });
    dds_lset_subscription_matched(
        listener.l, [](dds_entity_t, dds_subscription_matched_status_t s, void* self) {
          static_cast<CycloneReader*>(self)->tracker_.matched(static_cast<int>(s.current_count));
        });
    dds_lset_requested_incompatible_qos(
        listener.l, [](dds_entity_t, dds_requested_incompatible_qos_status_t s, void* self) {
          static_cast<CycloneReader*>(self)->tracker_.incompatible_qos(
              s.total_count,
              cyclone_policy_name(static_cast<dds_qos_policy_id_t>(s.last_policy_id)));
        });
    dds_lset_requested_deadline_missed(
        listener.l, [](dds_entity_t, dds_requested_deadline_missed_status_t s, void* self) {
          static_cast<CycloneReader*>(self)->tracker_.deadline_missed(s.total_count);
        });
    dds_lset_sample_lost(listener.l, [](dds_entity_t, dds_sample_lost_status_t s, void* self) {
      static_cast<CycloneReader*>(self)->tracker_.sample_lost(s.total_count);
    });
    reader_ = dds_create_reader(participant_entity, topic, qos.q, listener.l);
    if (reader_ < 0)
      throw Error("Cyclone DDS: cannot create reader on '" + r.topic.name +
                  "': " + rc_text(reader_));
    // Samples that arrived while the reader was being created (transient-local history from
    // a local writer) raised no listener call we could act on: drain them now.
    on_data_available(reader_);
  }
  ~CycloneReader() override { dds_delete(reader_); }

  EndpointStatus status() const override { return tracker_.snapshot(); }
  bool wait_for_matched(int count, std::chrono::nanoseconds timeout) override {
    return tracker_.wait_for_matched(count, timeout);
  }
  bool wait_for_data(std::chrono::nanoseconds timeout) override {
    return tracker_.wait_for_data(timeout);
  }

  bool take(void* sample) override {
    tracker_.clear_pending();
    const bool got = take_next(reader_, [&](const std::byte* data, std::size_t size) {
      return type().deserialize(data, size, sample);
    });
    if (got) tracker_.found_sample();
    return got;
  }

  bool take_serialized(std::vector<std::byte>& out, RawSampleInfo* info) override {
    return take_serialized_each(1, [&](std::span<const std::byte> cdr, const RawSampleInfo& i) {
             out.assign(cdr.begin(), cdr.end());
             if (info != nullptr) *info = i;
           }) == 1;
  }

  std::size_t take_serialized_each(std::size_t max, const RawVisitor& each) override {
    return take_raw(reader_, max, each);
  }

 private:
  // take_serialized_each on `reader` (the listener's argument before reader_ is set).
  std::size_t take_raw(dds_entity_t reader, std::size_t max, const RawVisitor& each) {
    constexpr std::size_t kBatch = 64;
    tracker_.clear_pending();
    std::array<ddsi_serdata*, kBatch> sds{};
    std::array<dds_sample_info_t, kBatch> infos{};
    std::size_t n = 0;
    while (n < max) {
      const auto want = static_cast<std::uint32_t>(std::min(kBatch, max - n));
      const dds_return_t k = dds_takecdr(reader, sds.data(), want, infos.data(), DDS_ANY_STATE);
      if (k <= 0) break;
      // Every serdata taken is unref'd, also when `each` throws.
      std::size_t next = 0;
      struct Unref {
        std::array<ddsi_serdata*, kBatch>& sds;
        std::size_t& next;
        std::size_t count;
        ~Unref() {
          for (; next < count; ++next) ddsi_serdata_unref(sds[next]);
        }
      } unref{sds, next, static_cast<std::size_t>(k)};
      for (; next < static_cast<std::size_t>(k); ++next) {
        if (infos[next].valid_data) {  // dispose/unregister: key only, skipped
          RawSampleInfo info;
          info.source_timestamp_ns = infos[next].source_timestamp;
          info.writer_guid = writer_guid(reader, infos[next].publication_handle);
          with_bytes(sds[next], [&](const std::byte* data, std::size_t size) {
            each(std::span<const std::byte>(data, size), info);
            return true;
          });
          ++n;
        }
        ddsi_serdata_unref(sds[next]);
      }
      if (static_cast<std::uint32_t>(k) < want) break;
    }
    if (n > 0) tracker_.found_sample();
    return n;
  }

  // Takes serdatas until one is a valid sample that `consume` accepts. Invalid samples
  // (dispose/unregister) carry only a key in XCDR2 and are skipped; every serdata is unref'd.
  template <class F>
  static bool take_next(dds_entity_t reader, F&& consume, dds_sample_info_t* out_info = nullptr) {
    for (;;) {
      ddsi_serdata* sd = nullptr;
      dds_sample_info_t info{};
      const dds_return_t n = dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE);
      if (n <= 0) return false;
      const bool ok = info.valid_data && with_bytes(sd, consume);
      ddsi_serdata_unref(sd);
      if (ok) {
        if (out_info != nullptr) *out_info = info;
        return true;
      }
    }
  }

  // Cyclone's sample info names the writer by a local handle; its GUID comes from the matched
  // publication data (looked up once per writer, cached).
  std::array<std::uint8_t, 16> writer_guid(dds_entity_t reader, dds_instance_handle_t handle) {
    std::lock_guard lock(guid_mutex_);
    if (const auto it = guids_.find(handle); it != guids_.end()) return it->second;
    std::array<std::uint8_t, 16> guid{};
    if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, handle)) {
      std::memcpy(guid.data(), ep->key.v, guid.size());
      dds_builtintopic_free_endpoint(ep);
      guids_.emplace(handle, guid);  // only cached when known (a writer may match late)
    }
    return guid;
  }

  // Runs on Cyclone's listener thread (and once at construction); `reader` is passed in because
  // the listener may fire before dds_create_reader has returned.
  void on_data_available(dds_entity_t reader) {
    if (on_raw_sample_) {
      std::lock_guard lock(drain_mutex_);
      take_raw(reader, SIZE_MAX, on_raw_sample_);
      return;
    }
    if (!on_sample_) {
      tracker_.data_available();
      return;
    }
    std::lock_guard lock(drain_mutex_);
    void* sample = scratch_.get();
    while (take_next(reader, [&](const std::byte* data, std::size_t size) {
      return type().deserialize(data, size, sample);
    }))
      on_sample_(sample);
  }

  std::shared_ptr<CycloneParticipant> participant_;
  StatusTracker tracker_;
  SampleCallback on_sample_;
  RawSampleCallback on_raw_sample_;
  std::mutex guid_mutex_;  // guards guids_
  std::unordered_map<dds_instance_handle_t, std::array<std::uint8_t, 16>> guids_;
  std::mutex drain_mutex_;                          // guards scratch_, serialises listener takes
  std::unique_ptr<void, void (*)(void*)> scratch_;  // listener-thread sample for on_sample
  dds_entity_t reader_ = 0;
};

class CycloneParticipant final : public ParticipantImpl,
                                 public std::enable_shared_from_this<CycloneParticipant> {
 public:
  explicit CycloneParticipant(const BackendOptions& o) : domain_(o.domain) {
    DomainRegistry::acquire(o.domain, o.config_file);
    Qos qos;
    dds_qset_entity_name(qos.q, o.name.c_str());
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(o.domain), qos.q, nullptr);
    if (participant_ < 0) {
      DomainRegistry::release(o.domain);
      const char* uri = std::getenv("CYCLONEDDS_URI");
      throw Error("Cyclone DDS: cannot create a participant in domain " + std::to_string(o.domain) +
                  " (" + rc_text(participant_) + "); configuration: " +
                  (o.config_file.empty() ? std::string("CYCLONEDDS_URI=") + (uri ? uri : "<unset>")
                                         : o.config_file));
    }
  }
  ~CycloneParticipant() override {
    dds_delete(participant_);
    DomainRegistry::release(domain_);
  }

  std::shared_ptr<WriterImpl> create_writer(const EndpointRequest& r) override {
    const Topic& t = topic(r, true);
    return std::make_shared<CycloneWriter>(shared_from_this(), r, participant_, t.entity,
                                           t.sertype);
  }
  std::shared_ptr<ReaderImpl> create_reader(const EndpointRequest& r) override {
    const Topic& t = topic(r, false);
    return std::make_shared<CycloneReader>(shared_from_this(), r, participant_, t.entity);
  }

 private:
  struct Topic {
    dds_entity_t entity = 0;
    const ddsi_sertype* sertype = nullptr;  // found by probe() when a writer needs it
  };

  const Topic& topic(const EndpointRequest& r, bool need_sertype) {
    std::lock_guard lock(mutex_);
    Topic& t = topics_[r.topic.name];
    const dds_topic_descriptor_t* desc = descriptor(r.topic.type_name);
    if (desc == nullptr) throw Error("Cyclone DDS: no descriptor for " + r.topic.type_name);
    if (t.entity == 0) {
      t.entity = dds_create_topic(participant_, desc, r.topic.name.c_str(), nullptr, nullptr);
      if (t.entity < 0) {
        const dds_return_t rc = t.entity;
        topics_.erase(r.topic.name);
        throw Error("Cyclone DDS: cannot create topic '" + r.topic.name + "': " + rc_text(rc));
      }
    }
    if (need_sertype && t.sertype == nullptr) t.sertype = probe(desc);
    return t;
  }

  // Cyclone 0.10 has no public call returning a topic's sertype (dds_get_entity_sertype came
  // in 0.11). But it interns equal sertypes per domain, so a sample written on a private
  // probe topic of the same descriptor comes back with a pointer to the very sertype of the
  // real topic (which exists already and keeps it alive).
  const ddsi_sertype* probe(const dds_topic_descriptor_t* desc) {
    const std::string name = "__bolter_sertype_probe_" + std::to_string(::getpid()) + "_" +
                             std::to_string(++probe_count_);
    const dds_entity_t topic = dds_create_topic(participant_, desc, name.c_str(), nullptr, nullptr);
    if (topic < 0) throw Error("Cyclone DDS: sertype probe topic failed: " + rc_text(topic));
    Qos qos;
    dds_qset_reliability(qos.q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(qos.q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos.q, DDS_HISTORY_KEEP_LAST, 1);
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(qos.q, 1, &xcdr1);
    const dds_entity_t reader = dds_create_reader(participant_, topic, qos.q, nullptr);
    const dds_entity_t writer = dds_create_writer(participant_, topic, qos.q, nullptr);
    const ddsi_sertype* found = nullptr;
    if (reader > 0 && writer > 0) {
      void* sample = std::calloc(1, desc->m_size);  // all-zero sample: valid for every type
      if (sample != nullptr && dds_write(writer, sample) == DDS_RETCODE_OK) {
        ddsi_serdata* sd = nullptr;
        dds_sample_info_t info{};
        if (dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) == 1) {
          found = sd->type;
          ddsi_serdata_unref(sd);
        }
      }
      std::free(sample);
    }
    if (writer > 0) dds_delete(writer);
    if (reader > 0) dds_delete(reader);
    dds_delete(topic);
    if (found == nullptr)
      throw Error(std::string("Cyclone DDS: could not find the sertype of ") + desc->m_typename);
    return found;
  }

  int domain_;
  dds_entity_t participant_ = 0;
  std::mutex mutex_;
  std::map<std::string, Topic> topics_;
  int probe_count_ = 0;
};

}  // namespace

std::shared_ptr<ParticipantImpl> make_cyclone_participant(const BackendOptions& options) {
  return std::make_shared<CycloneParticipant>(options);
}

}  // namespace bolter::transport::detail
