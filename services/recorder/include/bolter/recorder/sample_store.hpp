#pragma once
// Where a recording goes: the calls the recorder makes on its file, whatever the format. The
// SQLite bag (BagWriter) and MCAP (McapStore) implement it. No DDS.
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace bolter::recorder {

struct SampleRow {
  std::int64_t topic_id = 0;
  std::int64_t writer_id = 0;
  std::int64_t source_ns = 0;
  std::int64_t receive_ns = 0;
  std::optional<std::uint64_t> seq;
  std::optional<std::uint64_t> tick;
  std::span<const std::byte> data;
};

class SampleStore {
 public:
  virtual ~SampleStore() = default;
  // Run metadata and stored files, before and after the samples.
  virtual void set_metadata(const std::string& key, const std::string& value) = 0;
  virtual void add_file(const std::string& role, const std::string& path,
                        const std::string& content) = 0;
  // Returns the topic's id for add_writer and SampleRow.
  virtual std::int64_t add_topic(const std::string& name, const std::string& type_name,
                                 const std::string& idl, const std::string& qos) = 0;
  // A writer (DDS GUID, hex) first seen on a topic; returns its id for SampleRow.
  virtual std::int64_t add_writer(std::int64_t topic_id, const std::string& guid) = 0;
  // A batch: begin, add_sample..., commit. What a commit wrote survives the process's death.
  virtual void begin() = 0;
  virtual void add_sample(const SampleRow& row) = 0;
  virtual void commit() = 0;
  // Drops the open batch after a failed write; never throws.
  virtual void rollback() noexcept = 0;
  // Completes the file; the store is unusable afterwards.
  virtual void finish() = 0;
};

}  // namespace bolter::recorder
