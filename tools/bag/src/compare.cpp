#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "bolter/bag/bag_tools.hpp"
#include "bolter/recorder/sample_codec.hpp"

namespace bolter::bag {
namespace {

constexpr std::uint64_t kProgressEvery = 5000;

// (tick, topic order, key): the order in which a divergence is "first".
using SampleKey = std::tuple<std::uint64_t, std::size_t, std::string>;

struct Indexed {
  std::map<SampleKey, std::vector<std::byte>> samples;  // the first sample of each (key, tick)
};

Indexed index(const Recording& bag, const std::vector<std::string>& topics,
              const std::optional<std::string>& only_key) {
  Indexed out;
  for (std::size_t order = 0; order < topics.size(); ++order) {
    const auto* t = bag.find_topic(topics[order]);
    if (!t)
      throw recorder::BagError(bag.file().string() + ": does not hold topic '" + topics[order] +
                               "' (needed for the comparison)");
    const auto* codec = recorder::find_codec(t->type_name);
    if (!codec)
      throw recorder::BagError(bag.file().string() + ": type " + t->type_name +
                               " unknown to this build");
    recorder::SampleFilter f;
    f.topic_ids = {t->id};
    bag.for_each_sample(f, [&](const recorder::SampleView& v) {
      if (!v.tick) return true;
      const auto key = codec->key(v.data).value_or("?");
      if (only_key && key != *only_key) return true;
      out.samples.try_emplace({*v.tick, order, key}, v.data.begin(), v.data.end());
      return true;
    });
  }
  return out;
}

std::string describe_key(const std::string& topic, const std::string& key) {
  return key.empty() ? topic : fmt::format("{} [{}]", topic, key);
}

}  // namespace

CompareResult compare(const Recording& expected, const Recording& actual,
                      const CompareOptions& options, const Progress& progress) {
  CompareResult r;
  const auto want = index(expected, options.topics, options.key);
  const auto got = index(actual, options.topics, options.key);
  std::vector<const recorder::Codec*> codecs;
  for (const auto& name : options.topics)
    codecs.push_back(recorder::find_codec(expected.find_topic(name)->type_name));
  std::vector<recorder::FieldValue> a, b;
  std::uint64_t done = 0;
  for (const auto& [key, bytes] : want.samples) {
    if (progress && ++done % kProgressEvery == 0) progress(done, want.samples.size());
    const auto& [tick, order, instance] = key;
    const auto it = got.samples.find(key);
    if (it == got.samples.end()) {
      if (!r.first_missing)
        r.first_missing =
            fmt::format("{} tick {}", describe_key(options.topics[order], instance), tick);
      ++r.missing;
      continue;
    }
    const auto* codec = codecs[order];
    if (!codec->flatten(bytes, a) || !codec->flatten(it->second, b) || a.size() != b.size())
      throw recorder::BagError("malformed sample of " + options.topics[order]);
    ++r.compared_samples;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (options.ignored_fields.count(a[i].name)) continue;
      ++r.compared_values;
      const bool numeric = a[i].number && b[i].number;
      const double dev =
          numeric ? std::abs(*b[i].number - *a[i].number)
                  : (a[i].text == b[i].text ? 0.0 : std::numeric_limits<double>::infinity());
      Divergence d{options.topics[order], instance, tick, a[i].name, a[i].text, b[i].text, dev};
      if (numeric && !std::isnan(dev) && (!r.largest || dev > r.largest->deviation)) r.largest = d;
      const bool same_text = a[i].text == b[i].text;
      const bool divergent =
          !same_text && (options.tolerance == 0.0 || !numeric || !(dev <= options.tolerance));
      if (!divergent) continue;
      ++r.divergent_values;
      if (!r.first) r.first = d;  // samples are visited in (tick, topic, key) order
    }
  }
  for (const auto& [key, bytes] : got.samples)
    if (!want.samples.count(key)) ++r.extra;
  if (progress) progress(want.samples.size(), want.samples.size());
  return r;
}

std::string format_compare(const CompareResult& r, const CompareOptions& options) {
  std::string out =
      fmt::format("compared {} samples ({} values) of", r.compared_samples, r.compared_values);
  for (const auto& t : options.topics) out += " " + t;
  out +=
      options.tolerance == 0.0 ? ", exact\n" : fmt::format(", tolerance {:g}\n", options.tolerance);
  if (r.largest)
    out +=
        fmt::format("largest deviation: {:.6g} at {} tick {} field {} (recorded {}, replay {})\n",
                    r.largest->deviation, describe_key(r.largest->topic, r.largest->key),
                    r.largest->tick, r.largest->field, r.largest->expected, r.largest->actual);
  if (r.first)
    out += fmt::format(
        "FIRST DIVERGENCE: {} tick {} field {}: recorded {}, replay {} (deviation {:.6g}); {} "
        "divergent values in all\n",
        describe_key(r.first->topic, r.first->key), r.first->tick, r.first->field,
        r.first->expected, r.first->actual, r.first->deviation, r.divergent_values);
  if (r.missing)
    out += fmt::format("MISSING in the replay: {} samples, the first {}\n", r.missing,
                       *r.first_missing);
  if (r.extra)
    out += fmt::format("EXTRA in the replay: {} samples not in the recording\n", r.extra);
  out += r.equal() ? "EQUAL: the replay reproduces the recording\n" : "DIVERGED\n";
  return out;
}

}  // namespace bolter::bag
