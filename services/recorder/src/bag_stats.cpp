#include "bolter/recorder/bag_stats.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "bolter/recorder/sample_codec.hpp"

namespace bolter::recorder {
namespace {

constexpr std::uint64_t kProgressEvery = 20000;

struct Seen {
  std::uint64_t seq;
  std::string key;
};

StreamStats stream_of(const std::string& guid, const std::string& key,
                      const std::vector<std::uint64_t>& seqs) {
  StreamStats s;
  s.writer_guid = guid;
  s.key = key;
  s.count = seqs.size();
  std::set<std::uint64_t> distinct;
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    if (!distinct.insert(seqs[i]).second) ++s.repeated;
    if (i > 0 && seqs[i] < seqs[i - 1]) ++s.reordered;
  }
  if (distinct.empty()) return s;
  s.first_seq = *distinct.begin();
  s.last_seq = *distinct.rbegin();
  s.missing = s.last_seq - s.first_seq + 1 - distinct.size();
  for (auto it = distinct.begin(), next = std::next(it); next != distinct.end(); ++it, ++next)
    if (*next != *it + 1) ++s.gaps;
  return s;
}

}  // namespace

BagStats analyze(const Recording& bag,
                 const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  BagStats out;
  const auto total = static_cast<std::uint64_t>(bag.sample_count());
  std::map<std::int64_t, std::size_t> topic_index;
  for (const auto& t : bag.topics()) {
    topic_index[t.id] = out.topics.size();
    TopicStats ts;
    ts.id = t.id;
    ts.name = t.name;
    ts.type_name = t.type_name;
    out.topics.push_back(std::move(ts));
  }
  std::map<std::int64_t, std::string> guid;
  for (const auto& w : bag.writers()) guid[w.id] = w.guid;
  // (topic, writer) -> samples in receive order
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<Seen>> streams;
  std::vector<const Codec*> codecs(out.topics.size());
  for (std::size_t i = 0; i < out.topics.size(); ++i)
    codecs[i] = find_codec(out.topics[i].type_name);
  std::uint64_t done = 0;
  bag.for_each_sample({}, [&](const SampleView& v) {
    // A file from elsewhere may hold a sample whose topic is not in its topics table.
    if (!topic_index.count(v.topic_id))
      throw BagError(bag.file().string() + ": sample " + std::to_string(v.id) +
                     " (row id): topic " + std::to_string(v.topic_id) +
                     " is not among the recording's topics");
    auto& t = out.topics[topic_index.at(v.topic_id)];
    if (t.count == 0) t.first_receive_ns = v.receive_ns;
    t.last_receive_ns = v.receive_ns;
    ++t.count;
    t.bytes += v.data.size();
    if (out.samples == 0) out.first_receive_ns = v.receive_ns;
    out.first_receive_ns = std::min(out.first_receive_ns, v.receive_ns);
    out.last_receive_ns = std::max(out.last_receive_ns, v.receive_ns);
    ++out.samples;
    if (!v.seq) {
      ++t.without_header;
    } else {
      const Codec* c = codecs[topic_index.at(v.topic_id)];
      std::string key;
      if (c && c->keyed) key = c->key(v.data).value_or("");
      streams[{v.topic_id, v.writer_id}].push_back({*v.seq, std::move(key)});
    }
    if (progress && ++done % kProgressEvery == 0) progress(done, total);
    return true;
  });
  for (auto& [id, samples] : streams) {
    auto& t = out.topics[topic_index.at(id.first)];
    ++t.writers;
    // Numbered per instance when one seq value appears under two keys.
    std::map<std::uint64_t, std::string> first_key;
    bool per_instance = false;
    for (const auto& s : samples) {
      auto [it, fresh] = first_key.emplace(s.seq, s.key);
      if (!fresh && it->second != s.key) per_instance = true;
    }
    t.per_instance = t.per_instance || per_instance;
    if (per_instance) {
      std::map<std::string, std::vector<std::uint64_t>> by_key;
      for (const auto& s : samples) by_key[s.key].push_back(s.seq);
      for (const auto& [key, seqs] : by_key)
        t.streams.push_back(stream_of(guid[id.second], key, seqs));
    } else {
      std::vector<std::uint64_t> seqs;
      for (const auto& s : samples) seqs.push_back(s.seq);
      t.streams.push_back(stream_of(guid[id.second], "", seqs));
    }
  }
  if (progress) progress(total, total);
  return out;
}

}  // namespace bolter::recorder
