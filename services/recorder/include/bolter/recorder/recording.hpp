#pragma once
// A recording as bolter-bag reads it, whatever its file format: the bag (SQLite, BagReader) or
// MCAP (bolter-recorder --format mcap, bolter-bag export --format mcap). No DDS.
//
// What an MCAP file maps back to (the inverse of McapStore's mapping):
//   Channel (topic, writer)  -> one topic per distinct topic name (type = its Schema's name,
//                               idl = the Schema's data, qos = the channel's "qos" metadata) and
//                               one writer per channel (guid = its "writer_guid" metadata)
//   Message                  -> sample: receive_ns = log_time, source_ns = publish_time,
//                               seq / tick = the sample's SampleHeader (as the recorder stores
//                               them in the bag), id = its place in the file (1, 2, ...)
//   Metadata "bolter.run"    -> metadata() ("bolter.run.start" when the run did not finish)
//   Metadata "bolter.file.ROLE" {path, content} -> files()
//   Metadata "bolter.recording" -> format_info() (else {format: mcap, library})
//   complete()               -> the file has its summary and "bolter.run"
// Samples come in file order, which is the order the recorder wrote them in (receive order).
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>

namespace bolter::recorder {

// Every failure to create, write or read a bag; the message names the file and the problem.
class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TopicRow {
  std::int64_t id = 0;
  std::string name;
  std::string type_name;
  std::string qos;
  std::string idl;
};

struct WriterRow {
  std::int64_t id = 0;
  std::int64_t topic_id = 0;
  std::string guid;
};

struct FileRow {
  std::string role;  // "deployment", "params", ...
  std::string path;
  std::string content;
};

// One stored sample as read back (data valid during the callback only).
struct SampleView {
  std::int64_t id = 0;
  std::int64_t topic_id = 0;
  std::int64_t writer_id = 0;
  std::int64_t source_ns = 0;
  std::int64_t receive_ns = 0;
  std::optional<std::uint64_t> seq;
  std::optional<std::uint64_t> tick;
  std::span<const std::byte> data;
};

struct SampleFilter {
  std::vector<std::int64_t> topic_ids;  // empty = all
  std::optional<std::int64_t> receive_from_ns;
  std::optional<std::int64_t> receive_to_ns;
};

class Recording {
 public:
  virtual ~Recording() = default;
  virtual const std::filesystem::path& file() const = 0;
  virtual std::map<std::string, std::string> format_info() const = 0;
  virtual bool complete() const = 0;  // the recorder finished (false after a crash)
  virtual std::map<std::string, std::string> metadata() const = 0;
  virtual std::vector<FileRow> files() const = 0;
  virtual std::vector<TopicRow> topics() const = 0;
  virtual const TopicRow* find_topic(const std::string& name) const = 0;
  virtual std::vector<WriterRow> writers() const = 0;
  virtual std::int64_t sample_count() const = 0;
  // In receive (insertion) order; return false from f to stop. Throws BagError.
  virtual void for_each_sample(const SampleFilter& filter,
                               const std::function<bool(const SampleView&)>& f) const = 0;
};

// Opens a recording by its content (the MCAP magic at offset 0, else the bag), not its name.
// Throws BagError naming the file and the problem.
std::unique_ptr<Recording> open_recording(const std::filesystem::path& file);

}  // namespace bolter::recorder
