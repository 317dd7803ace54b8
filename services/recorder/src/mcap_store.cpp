#include "bolter/recorder/mcap_store.hpp"

#include <fmt/format.h>

#include "bolter/mcap/writer.hpp"
#include "bolter/msgs/idl_text.hpp"
#include "bolter/recorder/bag.hpp"

namespace bolter::recorder {

namespace {

std::unique_ptr<mcap::Writer> open_writer(const std::filesystem::path& file, bool overwrite,
                                          mcap::WriterOptions o) {
  if (!overwrite && std::filesystem::exists(file))
    throw BagError(fmt::format("{}: exists (--overwrite replaces it)", file.string()));
  if (o.library.empty()) o.library = fmt::format("bolter-recorder {}", msgs::software_version());
  try {
    return std::make_unique<mcap::Writer>(file, o);
  } catch (const mcap::WriteError& e) {
    throw BagError(e.what());
  }
}

// The writer's errors as the recorder's: the sink and main report BagError.
template <typename F>
auto guarded(F&& f) {
  try {
    return f();
  } catch (const mcap::WriteError& e) {
    throw BagError(e.what());
  }
}

}  // namespace

McapStore::McapStore(const std::filesystem::path& file, bool overwrite, mcap::WriterOptions options)
    : w_(open_writer(file, overwrite, std::move(options))) {}

McapStore::~McapStore() = default;  // an unfinished file is closed with its summary

void McapStore::set_metadata(const std::string& key, const std::string& value) {
  run_[key] = value;
}

void McapStore::add_metadata(const std::string& name,
                             const std::map<std::string, std::string>& entries) {
  guarded([&] { w_->write_metadata(name, entries); });
}

void McapStore::add_file(const std::string& role, const std::string& path,
                         const std::string& content) {
  guarded([&] {
    w_->write_metadata("bolter.file." + role, {{"path", path}, {"content", content}});
  });
}

std::int64_t McapStore::add_topic(const std::string& name, const std::string& type_name,
                                  const std::string& idl, const std::string& qos) {
  auto [it, fresh] = schema_of_type_.try_emplace(type_name, 0);
  if (fresh) it->second = guarded([&] { return w_->add_schema(type_name, "omgidl", idl); });
  topics_.push_back({name, it->second, qos});
  return static_cast<std::int64_t>(topics_.size());
}

std::int64_t McapStore::add_writer(std::int64_t topic_id, const std::string& guid) {
  if (topic_id < 1 || static_cast<std::size_t>(topic_id) > topics_.size())
    throw BagError(
        fmt::format("{}: writer {} of unknown topic id {}", w_->file().string(), guid, topic_id));
  const auto& t = topics_[static_cast<std::size_t>(topic_id - 1)];
  const auto channel = guarded([&] {
    return w_->add_channel(t.schema_id, t.name, "cdr", {{"qos", t.qos}, {"writer_guid", guid}});
  });
  return std::int64_t{channel} + 1;
}

void McapStore::begin() {
  if (started_) return;
  guarded([&] { w_->write_metadata("bolter.run.start", run_); });
  started_ = true;
}

void McapStore::add_sample(const SampleRow& row) {
  guarded([&] {
    w_->write_message(static_cast<std::uint16_t>(row.writer_id - 1),
                      static_cast<std::uint32_t>(row.seq.value_or(0)),
                      static_cast<std::uint64_t>(row.receive_ns),
                      static_cast<std::uint64_t>(row.source_ns),
                      {reinterpret_cast<const std::uint8_t*>(row.data.data()), row.data.size()});
  });
}

void McapStore::commit() {
  guarded([&] { w_->flush(); });
}

void McapStore::rollback() noexcept { w_->discard_chunk(); }

void McapStore::finish() {
  guarded([&] {
    w_->write_metadata("bolter.run", run_);
    w_->close();
  });
}

}  // namespace bolter::recorder
