#pragma once
// The recording file ("bag"): one SQLite database in WAL mode. No DDS here: the recorder
// service, the bolter-bag tool and the tests share this code.
//
// Schema (format "bolter-bag", version kBagFormatVersion):
//   bolter_bag(key TEXT PRIMARY KEY, value TEXT)   format, version, created_ns, complete, ...
//   metadata(key TEXT PRIMARY KEY, value TEXT)     run metadata: git_describe, mode, vendor,
//                                                   tunings, deployment path, command line...
//   files(id, role, path, content BLOB)            deployment and parameter files, verbatim
//   types(id, name UNIQUE, idl TEXT)               the IDL text of every recorded type
//   topics(id, name UNIQUE, type_id, qos TEXT)     the reader QoS the recorder used
//   writers(id, topic_id, guid TEXT, UNIQUE(topic_id, guid))
//   samples(id, topic_id, writer_id, source_ns, receive_ns, seq, tick, data BLOB)
//           receive order; seq/tick = the sample's SampleHeader (NULL if it has none);
//           data = the serialized sample exactly as on the wire (XCDR1 with its 4-byte header).
//
// Crash safety: samples are inserted in batched transactions (BagWriter::commit); with WAL and
// synchronous=NORMAL a committed transaction survives the death of the process (SIGKILL), so a
// killed recorder leaves a file readable up to its last commit. finish() adds the index, sets
// complete=1, checkpoints and switches the file back to a single self-contained database.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolter/recorder/recording.hpp"
#include "bolter/recorder/sample_store.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace bolter::recorder {

inline constexpr const char* kBagFormat = "bolter-bag";
inline constexpr int kBagFormatVersion = 1;

// One thread at a time (the connection has no mutex of its own: SQLite's serialized mode
// locked one on every bind and step, ~20 % of the recorder's writer thread).
class BagWriter final : public SampleStore {
 public:
  // Creates a new bag; an existing file is an error unless overwrite (then it is replaced).
  explicit BagWriter(const std::filesystem::path& file, bool overwrite = false);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  const std::filesystem::path& file() const { return file_; }
  // Each of these commits at once (outside a batch).
  void set_metadata(const std::string& key, const std::string& value) override;
  void add_file(const std::string& role, const std::string& path,
                const std::string& content) override;
  std::int64_t add_topic(const std::string& name, const std::string& type_name,
                         const std::string& idl, const std::string& qos) override;
  // May be called inside a batch.
  std::int64_t add_writer(std::int64_t topic_id, const std::string& guid) override;

  void begin() override;
  void add_sample(const SampleRow& row) override;  // between begin() and commit()
  void commit() override;
  // Drops the open batch after a failed write (e.g. SQLITE_FULL): the file keeps exactly the
  // committed batches. Never throws.
  void rollback() noexcept override;
  bool in_batch() const { return in_batch_; }

  // Index, complete=1, checkpoint, single-file journal. The writer is unusable afterwards.
  void finish() override;

 private:
  void exec(const char* sql);
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_sample_ = nullptr;
  sqlite3_stmt* insert_writer_ = nullptr;
  bool in_batch_ = false;
  bool finished_ = false;
};

class BagReader final : public Recording {
 public:
  // Opens read-only and validates: a missing, empty, non-SQLite, foreign (no bolter_bag table or
  // another format), newer-version, truncated or corrupt file throws BagError saying which.
  explicit BagReader(const std::filesystem::path& file);
  ~BagReader() override;
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::filesystem::path& file() const override { return file_; }
  std::map<std::string, std::string> format_info() const override;  // the bolter_bag table
  bool complete() const override;  // finish() ran (false after a crash)
  std::map<std::string, std::string> metadata() const override;
  std::vector<FileRow> files() const override;
  std::vector<TopicRow> topics() const override;
  const TopicRow* find_topic(const std::string& name) const override;
  std::vector<WriterRow> writers() const override;
  std::int64_t sample_count() const override;
  // In receive (insertion) order; return false from f to stop.
  void for_each_sample(const SampleFilter& filter,
                       const std::function<bool(const SampleView&)>& f) const override;

 private:
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  std::vector<TopicRow> topics_;
};

// "0123...ef" (32 hex digits) of a 16-byte GUID.
std::string guid_to_hex(std::span<const std::uint8_t> guid);

}  // namespace bolter::recorder
