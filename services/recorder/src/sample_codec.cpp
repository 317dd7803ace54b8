#include "bolter/recorder/sample_codec.hpp"

#include <fmt/format.h>

#include <array>
#include <bolter/msgs/member_traits.hpp>
#include <type_traits>

namespace bolter::recorder {
namespace {

using msgs::kIsArray;
using msgs::kIsFixedString;
using msgs::kIsVector;

std::string double_text(double v) { return fmt::format("{:.17g}", v); }

struct Flattener {
  std::vector<FieldValue>& out;
  std::string prefix;
  bool in_key = false;

  template <class V>
  void operator()(const msgs::Field& field, const V& value) {
    const std::string name =
        prefix.empty() ? std::string(field.name) : prefix + "." + std::string(field.name);
    const bool saved = in_key;
    in_key = in_key || field.key;
    leaf(name, field.bound, value);
    in_key = saved;
  }

  void push(const std::string& name, std::string text, std::optional<double> number) {
    out.push_back({name, std::move(text), number, in_key});
  }

  template <class V>
  void leaf(const std::string& name, std::uint32_t bound, const V& value) {
    if constexpr (std::is_same_v<V, bool>) {
      push(name, value ? "true" : "false", value ? 1.0 : 0.0);
    } else if constexpr (std::is_enum_v<V>) {
      const auto i = static_cast<std::size_t>(value);
      const auto& names = msgs::EnumTraits<V>::kNames;
      push(name, i < names.size() ? std::string(names[i]) : std::to_string(i),
           static_cast<double>(i));
    } else if constexpr (std::is_floating_point_v<V>) {
      push(name, double_text(static_cast<double>(value)), static_cast<double>(value));
    } else if constexpr (std::is_integral_v<V>) {
      // uint8 is an unsigned char: print the number, not the character.
      if constexpr (std::is_signed_v<V>)
        push(name, std::to_string(static_cast<long long>(value)), static_cast<double>(value));
      else
        push(name, std::to_string(static_cast<unsigned long long>(value)),
             static_cast<double>(value));
    } else if constexpr (kIsFixedString<V>) {
      push(name, value.to_string(), std::nullopt);
    } else if constexpr (std::is_same_v<V, std::string>) {
      push(name, value, std::nullopt);
    } else if constexpr (kIsArray<V>) {
      for (std::size_t i = 0; i < value.size(); ++i)
        leaf(fmt::format("{}[{}]", name, i), 0, value[i]);
    } else if constexpr (kIsVector<V>) {
      push(name + ".size", std::to_string(value.size()), static_cast<double>(value.size()));
      if (bound == 0) {  // unbounded: one cell, elements joined by ';'
        std::vector<FieldValue> parts;
        Flattener inner{parts, "", in_key};
        for (const auto& e : value) inner.leaf("e", 0, e);
        std::string joined;
        for (const auto& p : parts) joined += (joined.empty() ? "" : ";") + p.text;
        push(name, joined, std::nullopt);
        return;
      }
      for (std::size_t i = 0; i < bound; ++i) {
        const std::string n = fmt::format("{}[{}]", name, i);
        if (i < value.size()) {
          leaf(n, 0, value[i]);
        } else {  // absent element: empty cells, as many as an element would give
          std::vector<FieldValue> shape;
          Flattener inner{shape, "", in_key};
          inner.leaf(n, 0, typename V::value_type{});
          for (auto& s : shape) push(s.name, "", std::nullopt);
        }
      }
    } else if constexpr (msgs::Message<V>) {
      Flattener inner{out, name, in_key};
      msgs::StructTraits<V>::visit(value, inner);
    } else {
      static_assert(!sizeof(V*), "sample_codec: a member type it does not know");
    }
  }
};

template <class T>
concept HasHeader = requires(const T& t) {
  {t.header().seq()};
};

template <class T>
bool flatten(std::span<const std::byte> cdr, std::vector<FieldValue>& out) {
  thread_local T sample;
  if (!decode(cdr, sample)) return false;
  out.clear();
  Flattener f{out, ""};
  msgs::StructTraits<T>::visit(static_cast<const T&>(sample), f);
  return true;
}

template <class T>
std::vector<std::string> columns() {
  std::vector<FieldValue> fields;
  Flattener f{fields, ""};
  const T sample{};
  msgs::StructTraits<T>::visit(sample, f);
  std::vector<std::string> names;
  for (auto& v : fields) names.push_back(std::move(v.name));
  return names;
}

template <class T>
std::optional<HeaderFields> header(std::span<const std::byte> cdr) {
  if constexpr (HasHeader<T>) {
    thread_local T sample;
    if (!decode(cdr, sample)) return std::nullopt;
    const auto& h = sample.header();
    return HeaderFields{h.seq(), h.stamp_ns(), h.tick()};
  } else {
    return std::nullopt;
  }
}

template <class T>
std::optional<std::string> key(std::span<const std::byte> cdr) {
  std::vector<FieldValue> fields;
  if (!flatten<T>(cdr, fields)) return std::nullopt;
  std::string k;
  for (const auto& f : fields)
    if (f.key) k += (k.empty() ? "" : ",") + f.text;
  return k;
}

template <class T>
bool valid(std::span<const std::byte> cdr) {
  thread_local T sample;
  return decode(cdr, sample);
}

template <class T>
Codec make() {
  return Codec{msgs::StructTraits<T>::kTypeName,
               msgs::StructTraits<T>::kKeyed,
               &columns<T>,
               &flatten<T>,
               &header<T>,
               &key<T>,
               &valid<T>};
}

}  // namespace

const Codec* find_codec(std::string_view type_name) {
  static const std::array<Codec, BOLTER_MSGS_STRUCT_COUNT> all = {
#define BOLTER_RECORDER_CODEC_(scope, name, c_name) make<::scope::name>(),
      BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_RECORDER_CODEC_)
#undef BOLTER_RECORDER_CODEC_
  };
  for (const Codec& c : all)
    if (c.type_name == type_name) return &c;
  return nullptr;
}

}  // namespace bolter::recorder
