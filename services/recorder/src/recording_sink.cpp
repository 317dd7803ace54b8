#include "bolter/recorder/recording_sink.hpp"

#include "bolter/msgs/idl_text.hpp"
#include "bolter/recorder/sample_codec.hpp"

#include <utility>

namespace bolter::recorder {

RecordingSink::RecordingSink(SampleStore& store, SinkOptions options,
                             std::function<void(const SinkStats&)> on_commit)
    : bag_(store), options_(options), on_commit_(std::move(on_commit)) {
  if (options_.commit_period <= std::chrono::milliseconds::zero() ||
      options_.commit_period > kMaxCommitPeriod)
    throw BagError("commit period must be in (0, 100] ms, got " +
                   std::to_string(options_.commit_period.count()) + " ms");
}

RecordingSink::~RecordingSink() {
  try {
    stop();
  } catch (...) {  // already reported by an explicit stop(); nothing more to do here
  }
}

int RecordingSink::add_topic(const std::string& name, const std::string& type_name,
                             const std::string& qos) {
  const auto id = bag_.add_topic(name, type_name, msgs::idl_definition(type_name), qos);
  topics_.push_back({id, find_codec(type_name), {}});
  stats_.per_topic.push_back(0);
  return static_cast<int>(topics_.size() - 1);
}

void RecordingSink::start() {
  thread_ = std::thread([this] { run(); });
}

void RecordingSink::push(int topic, const Guid& writer, std::int64_t source_ns,
                         std::int64_t receive_ns, std::span<const std::byte> cdr) {
  std::lock_guard lock(mutex_);
  pending_.entries.push_back(
      {topic, writer, source_ns, receive_ns, pending_.bytes.size(), cdr.size()});
  pending_.bytes.insert(pending_.bytes.end(), cdr.begin(), cdr.end());
  ++stats_.pushed;
}

void RecordingSink::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

std::optional<std::string> RecordingSink::failure() const {
  std::lock_guard lock(mutex_);
  if (!error_) return std::nullopt;
  try {
    std::rethrow_exception(error_);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown storage error";
  }
}

SinkStats RecordingSink::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void RecordingSink::run() {
  Batch batch;
  for (;;) {
    bool last = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, options_.commit_period, [&] { return stopping_; });
      last = stopping_;
      std::swap(batch, pending_);  // the producers continue into the emptied buffers
    }
    try {
      if (!batch.entries.empty()) write(batch);
    } catch (...) {
      bag_.rollback();
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      return;
    }
    batch.clear();
    if (last) return;
  }
}

void RecordingSink::write(const Batch& batch) {
  std::vector<std::uint64_t> per_topic(topics_.size(), 0);
  bag_.begin();
  for (const Entry& e : batch.entries) {
    auto& slot = topics_[static_cast<std::size_t>(e.topic)];
    std::int64_t writer_id = 0;
    for (const auto& [guid, id] : slot.writers)
      if (guid == e.writer) writer_id = id;
    if (writer_id == 0) {
      writer_id = bag_.add_writer(slot.id, guid_to_hex(e.writer));
      slot.writers.emplace_back(e.writer, writer_id);
    }
    const std::span<const std::byte> data(batch.bytes.data() + e.offset, e.size);
    SampleRow row{slot.id, writer_id, e.source_ns, e.receive_ns, std::nullopt, std::nullopt, data};
    if (slot.codec != nullptr)
      if (const auto h = slot.codec->header(data)) {
        row.seq = h->seq;
        row.tick = h->tick;
      }
    bag_.add_sample(row);
    ++per_topic[static_cast<std::size_t>(e.topic)];
  }
  bag_.commit();
  SinkStats snapshot;
  {
    std::lock_guard lock(mutex_);
    stats_.committed += batch.entries.size();
    ++stats_.batches;
    for (std::size_t i = 0; i < per_topic.size(); ++i) stats_.per_topic[i] += per_topic[i];
    snapshot = stats_;
  }
  if (on_commit_) on_commit_(snapshot);
}

}  // namespace bolter::recorder
