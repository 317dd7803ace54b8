// Deserialization of every topic type from bytes off the wire or out of a recording: the one
// checked decoder (bolter/transport/cdr.hpp) through the transport's type support (both
// backends) and through the recorder's sample codec (the recorder, every bag tool). The first
// byte picks the type; the rest is the serialized sample (XCDR1 with its encapsulation header).
// Both paths must agree on what is well-formed; accepted bytes must be a sample that serializes,
// and serializing is stable: bytes -> sample -> bytes' -> sample' -> bytes'' gives
// bytes' == bytes''.
#include <bolter/recorder/sample_codec.hpp>
#include <bolter/transport/detail/endpoint_impl.hpp>
#include <bolter/transport/error.hpp>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzz_check.hpp"

namespace bt = bolter::transport;

namespace {

#define BOLTER_FUZZ_TYPE_(scope, name, c_name) &bt::detail::type_support<::scope::name>(),
const bt::detail::TypeSupport* const kTypes[] = {BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_FUZZ_TYPE_)};
#undef BOLTER_FUZZ_TYPE_
constexpr std::size_t kTypeCount = sizeof kTypes / sizeof kTypes[0];

struct Sample {
  explicit Sample(const bt::detail::TypeSupport& t) : type(t), p(t.create()) {}
  ~Sample() { type.destroy(p); }
  Sample(const Sample&) = delete;
  Sample& operator=(const Sample&) = delete;
  const bt::detail::TypeSupport& type;
  void* p;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto& type = *kTypes[data[0] % kTypeCount];
  const auto* bytes = reinterpret_cast<const std::byte*>(data + 1);
  Sample first(type);
  const bool accepted = type.deserialize(bytes, size - 1, first.p);
  const auto* codec = bolter::recorder::find_codec(type.type_name);
  if (!codec) bolter::fuzz::fail(type.type_name, "the recorder's codec does not know the type");
  const std::span<const std::byte> cdr(bytes, size - 1);
  std::vector<bolter::recorder::FieldValue> fields;
  if (codec->valid(cdr) != accepted || codec->flatten(cdr, fields) != accepted)
    bolter::fuzz::fail(type.type_name, "the transport and the recorder's codec disagree on it");
  if (!accepted) return 0;
  try {
    type.check_bounds(first.p);
  } catch (const bt::Error& e) {
    // Accepted bytes with a sequence longer than its IDL bound: the writers refuse to send such
    // a sample (named in the error), so the readers must not be handed one either.
    bolter::fuzz::fail(type.type_name, std::string("deserialize accepted a sample out of its "
                                                   "bounds: ") +
                                           e.what());
  }
  std::vector<std::byte> once, twice;
  type.serialize(first.p, once);
  Sample second(type);
  if (!type.deserialize(once.data(), once.size(), second.p))
    bolter::fuzz::fail(type.type_name, "its own serialization does not deserialize");
  type.serialize(second.p, twice);
  if (once != twice) bolter::fuzz::fail(type.type_name, "serialization is not stable");
  return 0;
}
