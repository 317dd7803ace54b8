#pragma once
// A recording written straight to MCAP (bolter-recorder --format mcap): common/mcap's writer
// behind the recorder's SampleStore calls. No DDS.
//
// The mapping (the same as `bolter-bag export --format mcap`):
//   topic + writer  -> one Channel (metadata: qos, writer_guid), its type's IDL as omgidl Schema
//   sample          -> Message: log_time = receive time, publish_time = source time stamp,
//                      sequence = low 32 bits of header.seq
//   metadata        -> Metadata "bolter.run" at finish (all of it, as the bag's table), and
//                      "bolter.run.start" when the first batch is written (what is known
//                      then), so that a killed recorder's file still says what the run was
//   stored files    -> Metadata "bolter.file.ROLE" {path, content}
//   commit          -> the open chunk is written and flushed: a crash loses at most one batch;
//                      the summary (indexes, statistics) is written by finish() only, so a
//                      killed recorder's file is read as a stream, up to its last commit.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bolter/mcap/writer.hpp"
#include "bolter/recorder/sample_store.hpp"

namespace bolter::recorder {

class McapStore final : public SampleStore {
 public:
  // Creates the file; an existing one is an error (BagError) unless overwrite. An empty
  // options.library is "bolter-recorder VERSION".
  McapStore(const std::filesystem::path& file, bool overwrite, mcap::WriterOptions options = {});
  ~McapStore() override;

  void set_metadata(const std::string& key, const std::string& value) override;
  void add_file(const std::string& role, const std::string& path,
                const std::string& content) override;
  std::int64_t add_topic(const std::string& name, const std::string& type_name,
                         const std::string& idl, const std::string& qos) override;
  std::int64_t add_writer(std::int64_t topic_id, const std::string& guid) override;
  void begin() override;
  void add_sample(const SampleRow& row) override;
  void commit() override;
  void rollback() noexcept override;
  void finish() override;

  // One more Metadata record of the caller's (bolter-bag export: "bolter.recording").
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& entries);

 private:
  struct Topic {
    std::string name;
    std::uint16_t schema_id = 0;
    std::string qos;
  };
  std::unique_ptr<mcap::Writer> w_;
  std::map<std::string, std::uint16_t> schema_of_type_;
  std::vector<Topic> topics_;  // id - 1
  std::map<std::string, std::string> run_;
  bool started_ = false;
};

}  // namespace bolter::recorder
