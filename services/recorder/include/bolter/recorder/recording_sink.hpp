#pragma once
// The recorder's storage side: samples pushed from the DDS thread are queued in memory and a
// writer thread inserts them into the bag in one transaction every commit period (<= 100 ms),
// so a crash loses at most one period. No DDS here (the service's main.cpp is the adapter).
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace bolter::recorder {

using Guid = std::array<std::uint8_t, 16>;

// The longest commit period allowed: at most 100 ms of data lost on a crash.
inline constexpr std::chrono::milliseconds kMaxCommitPeriod{100};

struct SinkOptions {
  std::chrono::milliseconds commit_period{50};  // (0, kMaxCommitPeriod]
};

struct SinkStats {
  std::uint64_t pushed = 0;     // samples handed to the sink
  std::uint64_t committed = 0;  // samples in committed transactions
  std::uint64_t batches = 0;
  std::vector<std::uint64_t> per_topic;  // committed, by topic index
};

class RecordingSink {
 public:
  // on_commit runs on the writer thread after every commit (e.g. a commit log for tests).
  RecordingSink(SampleStore& store, SinkOptions options,
                std::function<void(const SinkStats&)> on_commit = {});
  ~RecordingSink();
  RecordingSink(const RecordingSink&) = delete;
  RecordingSink& operator=(const RecordingSink&) = delete;

  // Before start(): registers a topic (type, IDL text, QoS description); returns its index.
  int add_topic(const std::string& name, const std::string& type_name, const std::string& qos);
  void start();
  // Any thread. Copies the bytes.
  void push(int topic, const Guid& writer, std::int64_t source_ns, std::int64_t receive_ns,
            std::span<const std::byte> cdr);
  // Commits everything pushed so far and stops the writer thread. Rethrows a storage error.
  void stop();
  // The storage error that stopped the writer thread (e.g. the disk is full), empty while it
  // runs. What was committed before it stays in the file; nothing is written after it.
  std::optional<std::string> failure() const;
  SinkStats stats() const;

 private:
  struct Entry {
    int topic;
    Guid writer;
    std::int64_t source_ns;
    std::int64_t receive_ns;
    std::size_t offset;
    std::size_t size;
  };
  struct Batch {
    std::vector<Entry> entries;
    std::vector<std::byte> bytes;
    void clear() {
      entries.clear();
      bytes.clear();
    }
  };
  void run();
  void write(const Batch& batch);

  SampleStore& bag_;
  SinkOptions options_;
  std::function<void(const SinkStats&)> on_commit_;
  struct TopicSlot {
    std::int64_t id;
    const Codec* codec;  // nullptr: a type without a codec (no seq/tick columns)
    std::vector<std::pair<Guid, std::int64_t>> writers;  // few per topic: linear search
  };
  std::vector<TopicSlot> topics_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  Batch pending_;
  bool stopping_ = false;
  std::exception_ptr error_;
  SinkStats stats_;
  std::thread thread_;
};

}  // namespace bolter::recorder
