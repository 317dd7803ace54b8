// Deterministic sample generator for tests: fills EVERY field of any IDL struct from a seed,
// driven by the generated reflection (no field list written by hand), so round-trip tests
// cover whatever the IDL contains.
//
//   auto s = bolter::msgs::testing::make_sample<bolter::msg::ShaperStatus>(seed, instance);
//
// Same (type, seed, instance) -> same sample, on every run and in every process. Values
// exercise the encoding: integer extremes, negative zero, subnormal, huge and infinite doubles,
// a NaN with a payload, every enumerator, empty and full-length strings with multi-byte UTF-8,
// sequences from empty to their bound, arrays. Key members are set from `instance` instead
// (numeric keys = instance, string keys = "instance-<n>"), so a test controls which instance a
// sample belongs to.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <bolter/msgs.hpp>
#include <bolter/msgs/member_traits.hpp>

namespace bolter::msgs::testing {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : next() % n; }

 private:
  std::uint64_t state_;
};

namespace detail {

using ::bolter::msgs::kIsArray;
using ::bolter::msgs::kIsFixedString;
using ::bolter::msgs::kIsVector;

inline constexpr std::uint32_t kUnboundedMax = 12;  // max length used for unbounded containers

inline std::uint64_t mix_name(std::string_view name) {  // FNV-1a, stable across runs
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

// A string of at most max_bytes UTF-8 bytes (a code point is never cut in half).
inline std::string make_string(SplitMix64& rng, std::size_t max_bytes) {
  static const std::array<std::string_view, 10> kPieces = {"a",
                                                           "Z",
                                                           "0",
                                                           " ",
                                                           "_",
                                                           "\xC3\xA9" /* é */,
                                                           "\xC3\x9F" /* ß */,
                                                           "\xE6\xBC\xA2" /* 漢 */,
                                                           "\xF0\x9F\x98\x80" /* 😀 */,
                                                           "/"};
  // Lengths: empty, full, or anything in between.
  const std::uint64_t pick = rng.below(4);
  const std::size_t target = pick == 0 ? 0 : pick == 1 ? max_bytes : rng.below(max_bytes + 1);
  std::string s;
  while (s.size() < target) {
    const std::string_view piece = kPieces[rng.below(kPieces.size())];
    if (s.size() + piece.size() > target) {
      if (target - s.size() >= 1) s += 'x';
      continue;
    }
    s += piece;
  }
  return s;
}

template <class V>
V make_floating(SplitMix64& rng) {
  using L = std::numeric_limits<V>;
  switch (rng.below(12)) {
    case 0:
      return V(0);
    case 1:
      return -V(0);
    case 2:
      return L::denorm_min();
    case 3:
      return L::max();
    case 4:
      return L::lowest();
    case 5:
      return L::infinity();
    case 6:
      return -L::infinity();
    case 7: {  // a quiet NaN with a payload: must cross every hop bit for bit
      if constexpr (sizeof(V) == 8)
        return std::bit_cast<V>(0x7ff8000000000000ULL | (rng.next() & 0xffffULL));
      else
        return std::bit_cast<V>(0x7fc00000U | static_cast<std::uint32_t>(rng.next() & 0xffU));
    }
    default: {  // an ordinary signed value with a random mantissa
      const double mantissa = static_cast<double>(rng.next() >> 11) / 9007199254740992.0;
      const int exponent = static_cast<int>(rng.below(41)) - 20;
      const double v = (rng.next() & 1 ? -1.0 : 1.0) * mantissa * std::ldexp(1.0, exponent);
      return static_cast<V>(v);
    }
  }
}

template <class V>
V make_integer(SplitMix64& rng) {
  using L = std::numeric_limits<V>;
  switch (rng.below(6)) {
    case 0:
      return L::min();
    case 1:
      return L::max();
    case 2:
      return V(0);
    default:
      return static_cast<V>(rng.next());
  }
}

template <class V>
void fill_value(SplitMix64& rng, std::uint32_t bound, V& value);

template <Message T>
struct Filler {
  SplitMix64& rng;
  std::uint32_t instance;
  template <class V>
  void operator()(const Field& field, V& value) {
    if (field.key) {
      if constexpr (std::is_arithmetic_v<V> && !std::is_same_v<V, bool>) {
        value = static_cast<V>(instance);
        return;
      } else if constexpr (kIsFixedString<V> || std::is_same_v<V, std::string>) {
        value = std::string("instance-") + std::to_string(instance);
        return;
      }
    }
    fill_value(rng, field.bound, value);
  }
};

template <class V>
void fill_value(SplitMix64& rng, std::uint32_t bound, V& value) {
  if constexpr (std::is_same_v<V, bool>) {
    value = (rng.next() & 1) != 0;
  } else if constexpr (std::is_enum_v<V>) {
    value = static_cast<V>(rng.below(EnumTraits<V>::kNames.size()));
  } else if constexpr (std::is_floating_point_v<V>) {
    value = make_floating<V>(rng);
  } else if constexpr (std::is_integral_v<V>) {
    value = make_integer<V>(rng);
  } else if constexpr (kIsFixedString<V>) {
    value = make_string(rng, V::max_size);
  } else if constexpr (std::is_same_v<V, std::string>) {
    value = make_string(rng, kUnboundedMax);
  } else if constexpr (kIsArray<V>) {
    for (auto& e : value) fill_value(rng, 0, e);
  } else if constexpr (kIsVector<V>) {
    const std::uint32_t max = bound != 0 ? bound : kUnboundedMax;
    const std::uint64_t pick = rng.below(4);
    value.resize(pick == 0 ? 0 : pick == 1 ? max : rng.below(max + 1));
    for (auto& e : value) fill_value(rng, 0, e);
  } else if constexpr (Message<V>) {
    Filler<V> inner{rng, 0};
    StructTraits<V>::visit(value, inner);
  } else {
    static_assert(!sizeof(V*), "sample_generator: a member type it does not know");
  }
}

}  // namespace detail

template <Message T>
T make_sample(std::uint64_t seed, std::uint32_t instance = 1) {
  SplitMix64 rng(seed ^ detail::mix_name(StructTraits<T>::kTypeName));
  T sample;
  detail::Filler<T> filler{rng, instance};
  StructTraits<T>::visit(sample, filler);
  return sample;
}

}  // namespace bolter::msgs::testing
