#include <bolter/transport/participant.hpp>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include "backends.hpp"

namespace bolter::transport {
namespace {

const TopicInfo* find_in(const std::vector<TopicInfo>& extra, std::string_view name) {
  for (const TopicInfo& t : extra)
    if (t.name == name) return &t;
  return nullptr;
}

void check_config_file(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error("DDS configuration file '" + path + "' does not exist or is not a file");
}

}  // namespace

Participant Participant::create(const ParticipantOptions& options) {
  Participant p;
  p.vendor_ = options.vendor ? *options.vendor : default_vendor();
  p.domain_ = options.domain ? parse_domain(std::to_string(*options.domain)) : default_domain();
  check_config_file(options.config_file);
  if (!options.arm.empty())
    if (const auto error = arm_name_error(options.arm)) throw Error("participant arm: " + *error);
  p.arm_ = options.arm;
  for (const TopicInfo& t : options.extra_topics) {
    if (find_topic(t.name) != nullptr || find_in(p.extra_topics_, t.name) != nullptr)
      throw Error("extra topic '" + t.name + "' is already defined");
    if (detail::find_type_support(t.type_name) == nullptr)
      throw Error("extra topic '" + t.name + "': unknown IDL type '" + t.type_name + "'");
    qos_profile(t.default_profile);  // throws on an unknown profile
    p.extra_topics_.push_back(t);
  }
  if (const char* spec = std::getenv("BOLTER_FAULT_DROP"); spec && *spec) {
    p.drop_rules_ = parse_drop_rules(spec);
    for (const DropRule& r : p.drop_rules_)
      std::cerr << "bolter transport: FAULT INJECTION (BOLTER_FAULT_DROP): participant '"
                << options.name << "' drops " << r.fraction * 100.0 << " % of the samples it "
                << "receives on " << r.topic << (r.prefix ? "*" : "") << std::endl;
  }
  const detail::BackendOptions backend{p.domain_, options.name, options.config_file};
  p.impl_ = p.vendor_ == Vendor::kFast ? detail::make_fast_participant(backend)
                                       : detail::make_cyclone_participant(backend);
  return p;
}

TopicInfo Participant::topic_info(std::string_view name) const {
  // A plain name is this participant's arm's; a full one ("bolter/left/goal") any arm's.
  const TopicInfo* plain = find_in(extra_topics_, name);
  if (plain == nullptr) plain = find_topic(name);
  if (plain != nullptr) {
    TopicInfo t = *plain;
    t.name = arm_topic(arm_, t);
    return t;
  }
  if (const auto split = split_arm_topic(name))
    if (const TopicInfo* extra = find_in(extra_topics_, split->second); extra && extra->per_arm) {
      TopicInfo t = *extra;
      t.name = std::string(name);
      return t;
    }
  if (auto t = resolve_topic(name)) return *t;
  return transport::topic_info(name);  // throws, listing the known topics
}

detail::EndpointRequest Participant::request(std::string_view topic, std::string_view type_name,
                                             const std::string& profile,
                                             const std::optional<QosProfile>& qos,
                                             StatusCallback on_status,
                                             detail::SampleCallback on_sample,
                                             const detail::TypeSupport* type) const {
  if (!impl_) throw Error("participant was moved from");
  const TopicInfo info = topic_info(topic);
  if (!type_name.empty() && info.type_name != type_name)
    throw Error("topic '" + info.name + "' carries " + info.type_name + ", not " +
                std::string(type_name));
  if (type == nullptr) type = detail::find_type_support(info.type_name);
  if (type == nullptr)
    throw Error("topic '" + info.name + "': no type support for " + info.type_name);
  QosProfile q = qos ? *qos : qos_profile(profile.empty() ? info.default_profile : profile);
  validate(q);
  if (on_sample) {
    if (const auto fraction = drop_fraction(drop_rules_, info.name); fraction && *fraction > 0) {
      auto filter = std::make_shared<DropFilter>(*fraction, std::hash<std::string>{}(info.name));
      on_sample = [filter, inner = std::move(on_sample)](const void* s) {
        if (!filter->drop()) inner(s);
      };
    }
  }
  return {info, std::move(q), type, std::move(on_status), std::move(on_sample)};
}

RawWriter Participant::create_raw_writer(std::string_view topic, const EndpointOptions& options) {
  detail::EndpointRequest r =
      request(topic, {}, options.profile, options.qos, options.on_status, {}, nullptr);
  r.batch = options.batch;
  return RawWriter(impl_->create_writer(r));
}

RawReader Participant::create_raw_reader(std::string_view topic, const RawReaderOptions& options) {
  detail::EndpointRequest r =
      request(topic, {}, options.profile, options.qos, options.on_status, {}, nullptr);
  r.on_raw_sample = options.on_sample;
  // Listener readers lose BOLTER_FAULT_DROP's share, typed or raw alike.
  if (r.on_raw_sample)
    if (const auto fraction = drop_fraction(drop_rules_, r.topic.name); fraction && *fraction > 0) {
      auto filter = std::make_shared<DropFilter>(*fraction, std::hash<std::string>{}(r.topic.name));
      r.on_raw_sample = [filter, inner = std::move(r.on_raw_sample)](std::span<const std::byte> cdr,
                                                                     const RawSampleInfo& info) {
        if (!filter->drop()) inner(cdr, info);
      };
    }
  return RawReader(impl_->create_reader(r));
}

}  // namespace bolter::transport
