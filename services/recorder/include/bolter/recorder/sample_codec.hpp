#pragma once
// Serialized samples (XCDR1 with the 4-byte encapsulation header) <-> the generated message
// classes and a flat list of named fields, for every IDL struct, driven by the build-time
// reflection of common/msgs (no field list written by hand). No DDS.
//
//   const Codec* c = find_codec("bolter::msg::JointState");
//   std::vector<FieldValue> fields;
//   c->flatten(bytes, fields);   // joint=3, header.seq=..., position=..., ...
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <bolter/msgs.hpp>

namespace bolter::recorder {

// One leaf of a flattened sample. Names are dotted paths with indices: "header.tick",
// "target[2]", "amplitudes.size", "amplitudes[0]". Bounded sequences always give `size` plus
// one column per element up to the bound (missing elements: empty text), so every sample of a
// type has the same columns.
struct FieldValue {
  std::string name;
  std::string text;              // exact: doubles as %.17g, enums by name, bools true/false
  std::optional<double> number;  // numeric leaves (integers, doubles, bools, enum index)
  bool key = false;              // an @key member
};

struct HeaderFields {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t tick = 0;
};

struct Codec {
  std::string_view type_name;
  bool keyed = false;
  // The flat column names of this type (the names flatten() gives, in order).
  std::vector<std::string> (*columns)();
  // False if the bytes are not a well-formed sample of this type.
  bool (*flatten)(std::span<const std::byte> cdr, std::vector<FieldValue>& out);
  // The SampleHeader (nullopt: malformed, or the type has none).
  std::optional<HeaderFields> (*header)(std::span<const std::byte> cdr);
  // The key members' values joined by ',' ("3", "plant_emulator"); empty for unkeyed types.
  std::optional<std::string> (*key)(std::span<const std::byte> cdr);
  // True if the bytes are a well-formed sample of this type (the transport's checked decoder).
  bool (*valid)(std::span<const std::byte> cdr);
};

// nullptr for a type this build does not know.
const Codec* find_codec(std::string_view type_name);

// Typed helpers (tests, one-component replay).
template <msgs::Message T>
bool decode(std::span<const std::byte> cdr, T& out);
template <msgs::Message T>
std::vector<std::byte> encode(const T& sample);

}  // namespace bolter::recorder

#include <bolter/recorder/detail/sample_codec_impl.hpp>
