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

// Every sample of `topic` (none when it is not recorded); BagError for one that does not decode.
template <class T>
std::vector<T> samples_of(const recorder::Recording& bag, const std::string& topic) {
  std::vector<T> out;
  const auto* t = bag.find_topic(topic);
  if (!t) return out;
  recorder::SampleFilter f;
  f.topic_ids = {t->id};
  bag.for_each_sample(f, [&](const recorder::SampleView& v) {
    T s;
    if (!recorder::decode(v.data, s))
      throw recorder::BagError(fmt::format("{}: {}: sample {} (row id) is not a well-formed {}",
                                           bag.file().string(), topic, v.id, t->type_name));
    out.push_back(std::move(s));
    return true;
  });
  return out;
}

// The content of the recording's file of `role`, if it holds one: small UTF-8 YAML that
// `parse` (the services' own reader, which throws naming the problem) accepts; a BagError
// naming the stored file otherwise.
std::optional<std::string> stored_file(const recorder::Recording& bag, const std::string& role,
                                       const std::string& what,
                                       const std::function<void(const std::string&)>& parse);

}  // namespace bolter::bag
