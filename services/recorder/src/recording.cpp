// open_recording and the MCAP side of Recording (the mapping is described in recording.hpp).
#include "bolter/recorder/recording.hpp"

#include <fmt/format.h>

#include <array>
#include <fstream>
#include <limits>

#include "bolter/mcap/reader.hpp"
#include "bolter/recorder/bag.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace bolter::recorder {

namespace {

constexpr std::uint64_t kMaxNs =
    static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());

class McapRecording final : public Recording {
 public:
  explicit McapRecording(const std::filesystem::path& file) try : file_(file), r_(file) {
    map_channels();
    for (const auto& m : r_.metadata()) {
      if (m.name == "bolter.run") {
        metadata_ = m.entries;
        finished_ = true;
      }
      if (m.name == "bolter.run.start" && !finished_) metadata_ = m.entries;
      if (m.name == "bolter.recording") format_ = m.entries;
      if (m.name.rfind("bolter.file.", 0) == 0) {
        const auto path = m.entries.find("path");
        const auto content = m.entries.find("content");
        if (path == m.entries.end() || content == m.entries.end())
          throw BagError(fmt::format("{}: metadata record '{}' lacks its path or content",
                                     file_.string(), m.name));
        files_.push_back({m.name.substr(12), path->second, content->second});
      }
    }
    if (format_.empty()) format_ = {{"format", "mcap"}, {"library", r_.library()}};
  } catch (const mcap::ReadError& e) {
    throw BagError(e.what());
  }

  const std::filesystem::path& file() const override { return file_; }
  std::map<std::string, std::string> format_info() const override { return format_; }
  bool complete() const override { return r_.indexed() && finished_; }
  std::map<std::string, std::string> metadata() const override { return metadata_; }
  std::vector<FileRow> files() const override { return files_; }
  std::vector<TopicRow> topics() const override { return topics_; }
  const TopicRow* find_topic(const std::string& name) const override {
    for (const auto& t : topics_)
      if (t.name == name) return &t;
    return nullptr;
  }
  std::vector<WriterRow> writers() const override { return writers_; }
  std::int64_t sample_count() const override {
    return static_cast<std::int64_t>(std::min(r_.message_count(), kMaxNs));
  }

  void for_each_sample(const SampleFilter& filter,
                       const std::function<bool(const SampleView&)>& f) const override {
    std::vector<bool> wanted(topics_.size() + 1, filter.topic_ids.empty());
    for (auto id : filter.topic_ids)
      if (id >= 1 && static_cast<std::size_t>(id) <= topics_.size())
        wanted[static_cast<std::size_t>(id)] = true;
    SampleView v;
    std::int64_t id = 0;
    try {
      r_.for_each_message(
          [&](const mcap::Message& m) {
            ++id;
            const auto& [topic_id, writer_id] = of_channel_.at(m.channel_id);
            if (!wanted[static_cast<std::size_t>(topic_id)]) return true;
            if (m.log_time > kMaxNs || m.publish_time > kMaxNs)
              throw BagError(
                  fmt::format("{}: message {} (channel {}): a time beyond 2262 "
                              "(log_time {}, publish_time {})",
                              file_.string(), id, m.channel_id, m.log_time, m.publish_time));
            v.receive_ns = static_cast<std::int64_t>(m.log_time);
            if (filter.receive_from_ns && v.receive_ns < *filter.receive_from_ns) return true;
            if (filter.receive_to_ns && v.receive_ns > *filter.receive_to_ns) return true;
            v.id = id;
            v.topic_id = topic_id;
            v.writer_id = writer_id;
            v.source_ns = static_cast<std::int64_t>(m.publish_time);
            v.data = {reinterpret_cast<const std::byte*>(m.data.data()), m.data.size()};
            // As the recorder fills the bag's seq and tick columns: from the SampleHeader.
            v.seq.reset();
            v.tick.reset();
            if (const Codec* c = codecs_[static_cast<std::size_t>(topic_id)])
              if (const auto h = c->header(v.data)) {
                v.seq = h->seq;
                v.tick = h->tick;
              }
            return f(v);
          },
          mcap::Reader::Order::kFile);
    } catch (const mcap::ReadError& e) {
      throw BagError(e.what());
    }
  }

 private:
  // One topic per distinct topic name, one writer per channel (McapStore's mapping).
  void map_channels() {
    codecs_.push_back(nullptr);  // topic ids start at 1
    for (const auto& [cid, ch] : r_.channels()) {
      if (ch.message_encoding != "cdr")
        throw BagError(
            fmt::format("{}: channel {} ('{}') carries '{}' messages, not cdr (not a "
                        "bolter recording)",
                        file_.string(), cid, ch.topic, ch.message_encoding));
      const auto s = r_.schemas().find(ch.schema_id);
      if (s == r_.schemas().end())
        throw BagError(
            fmt::format("{}: channel {} ('{}') names schema {}, which the file does "
                        "not hold",
                        file_.string(), cid, ch.topic, ch.schema_id));
      const std::string type = s->second.name;
      // (The metadata by reference: Clang 14 cannot capture a structured binding.)
      const auto meta = [&md = ch.metadata](const char* k) {
        const auto it = md.find(k);
        return it == md.end() ? std::string() : it->second;
      };
      const TopicRow* t = find_topic(ch.topic);
      if (t && t->type_name != type)
        throw BagError(fmt::format("{}: topic '{}' has channels of two types, {} and {}",
                                   file_.string(), ch.topic, t->type_name, type));
      if (!t) {
        const auto tid = static_cast<std::int64_t>(topics_.size()) + 1;
        topics_.push_back({tid, ch.topic, type, meta("qos"),
                           std::string(s->second.data.begin(), s->second.data.end())});
        codecs_.push_back(find_codec(type));
        t = &topics_.back();
      }
      const std::int64_t wid = std::int64_t{cid} + 1;
      writers_.push_back({wid, t->id, meta("writer_guid")});
      of_channel_[cid] = {t->id, wid};
    }
  }

  std::filesystem::path file_;
  mcap::Reader r_;
  std::vector<TopicRow> topics_;
  std::vector<WriterRow> writers_;
  std::vector<const Codec*> codecs_;                                           // by topic id
  std::map<std::uint16_t, std::pair<std::int64_t, std::int64_t>> of_channel_;  // topic, writer
  std::map<std::string, std::string> metadata_, format_;
  std::vector<FileRow> files_;
  bool finished_ = false;
};

}  // namespace

std::unique_ptr<Recording> open_recording(const std::filesystem::path& file) {
  // Spec "Magic": 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n'; a bag starts with "SQLite format 3".
  constexpr std::array<char, 8> kMcap{'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  std::array<char, 8> head{};
  std::ifstream in(file, std::ios::binary);
  in.read(head.data(), head.size());
  if (in.gcount() == static_cast<std::streamsize>(head.size()) && head == kMcap)
    return std::make_unique<McapRecording>(file);
  return std::make_unique<BagReader>(file);
}

}  // namespace bolter::recorder
