#pragma once
// Reading what a recording holds, for bolter-bag's tools (internal): every sample of a topic
// decoded, and a stored file checked as strictly as its reader would read it.
#include <fmt/format.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bolter/recorder/recording.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace bolter::bag {

// Every sample of `topic` decoded, in the recording's order, to f(const T&) (none when the
// topic is not recorded); BagError naming the row for one that does not decode.
template <class T, class F>
void for_each_decoded(const recorder::Recording& bag, const std::string& topic, F&& f) {
  const auto* t = bag.find_topic(topic);
  if (!t) return;
  recorder::SampleFilter filter;
  filter.topic_ids = {t->id};
  bag.for_each_sample(filter, [&](const recorder::SampleView& v) {
    T s;  // fresh: nothing of the previous sample carries over
    if (!recorder::decode(v.data, s))
      throw recorder::BagError(fmt::format("{}: {}: sample {} (row id) is not a well-formed {}",
                                           bag.file().string(), topic, v.id, t->type_name));
    f(static_cast<const T&>(s));
    return true;
  });
}

// Every sample of `topic`, decoded (for_each_decoded).
template <class T>
std::vector<T> samples_of(const recorder::Recording& bag, const std::string& topic) {
  std::vector<T> out;
  for_each_decoded<T>(bag, topic, [&](const T& s) { out.push_back(s); });
  return out;
}

// The content of the recording's file of `role`, if it holds one: small UTF-8 YAML that
// `parse` (the services' own reader, which throws naming the problem) accepts; a BagError
// naming the stored file otherwise.
std::optional<std::string> stored_file(const recorder::Recording& bag, const std::string& role,
                                       const std::string& what,
                                       const std::function<void(const std::string&)>& parse);

}  // namespace bolter::bag
