#include "bolter/transport/cdr.hpp"

#include <bit>
#include <cstring>
#include <new>
#include <string>
#include <type_traits>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <bolter/msgs/member_traits.hpp>

namespace bolter::transport {
namespace {

using msgs::kIsArray;
using msgs::kIsFixedString;
using msgs::kIsVector;

// Walks the bytes by the IDL's reflection without building anything (see cdr.hpp). Alignment
// counts from the end of the encapsulation header.
class WireCheck {
 public:
  WireCheck(const std::byte* body, std::size_t size, bool swap)
      : body_(body), size_(size), swap_(swap) {}
  bool ok() const { return ok_; }

  template <class V>
  void operator()(const msgs::Field& field, const V& value) {
    if (ok_) walk(field.bound, value);
  }

 private:
  template <class V>
  void walk(std::uint32_t bound, const V& value) {
    if (!ok_) return;
    if constexpr (std::is_same_v<V, bool>) {
      skip(1, 1);
    } else if constexpr (std::is_enum_v<V>) {
      skip(4, 4);
    } else if constexpr (std::is_arithmetic_v<V>) {
      skip(sizeof(V), sizeof(V));
    } else if constexpr (kIsFixedString<V> || std::is_same_v<V, std::string>) {
      const auto n = length();
      skip(n, 1);  // bytes + NUL; fastcdr checks the terminator itself
    } else if constexpr (kIsArray<V>) {
      for (const auto& e : value) walk(0, e);
    } else if constexpr (kIsVector<V>) {
      const auto n = length();
      // Every element takes at least one byte, so more elements than bytes left is corrupt.
      if (!ok_ || (bound != 0 && n > bound) || n > size_ - pos_) {
        ok_ = false;
        return;
      }
      const typename V::value_type element{};
      for (std::uint32_t i = 0; i < n && ok_; ++i) walk(0, element);
    } else if constexpr (msgs::Message<V>) {
      msgs::StructTraits<V>::visit(value, *this);
    } else {
      static_assert(!sizeof(V*), "WireCheck: a member type it does not know");
    }
  }

  std::uint32_t length() {
    const std::size_t at = aligned(4);
    if (!ok_ || at > size_ || size_ - at < 4) {
      ok_ = false;
      return 0;
    }
    std::uint32_t n = 0;
    std::memcpy(&n, body_ + at, 4);
    if (swap_) n = __builtin_bswap32(n);
    pos_ = at + 4;
    return n;
  }
  std::size_t aligned(std::size_t align) const { return (pos_ + align - 1) / align * align; }
  void skip(std::size_t bytes, std::size_t align) {
    const std::size_t at = aligned(align);
    if (at > size_ || size_ - at < bytes) {
      ok_ = false;
      return;
    }
    pos_ = at + bytes;
  }

  const std::byte* body_;
  std::size_t size_;
  bool swap_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace

template <msgs::Message T>
bool decode_cdr(std::span<const std::byte> bytes, T& out) {
  // Only plain CDR (XCDR1) big or little endian: 00 00 / 00 01. Anything else is not ours.
  if (bytes.size() < kCdrEncapsulationSize || bytes[0] != std::byte{0} ||
      std::to_integer<int>(bytes[1]) > 1)
    return false;
  {
    constexpr bool kHostLittle = std::endian::native == std::endian::little;
    const bool little = std::to_integer<int>(bytes[1]) == 1;
    static const T shape{};  // only its member types are used
    WireCheck check(bytes.data() + kCdrEncapsulationSize, bytes.size() - kCdrEncapsulationSize,
                    little != kHostLittle);
    msgs::StructTraits<T>::visit(shape, check);
    if (!check.ok()) return false;
  }
  eprosima::fastcdr::FastBuffer buffer(
      const_cast<char*>(reinterpret_cast<const char*>(bytes.data())), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    out.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::bad_alloc&) {  // the walk makes this unreachable; kept as a last guard
    return false;
  }
  return true;
}

template <msgs::Message T>
std::vector<std::byte> encode_cdr(const T& sample) {
  const std::size_t capacity = T::getCdrSerializedSize(sample) + kCdrEncapsulationSize;
  std::vector<std::byte> out(capacity, std::byte{0});  // zeroed padding: equal samples, equal bytes
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(out.data()), capacity);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  sample.serialize(cdr);
  out.resize(cdr.getSerializedDataLength());
  return out;
}

#define BOLTER_TRANSPORT_CDR_INSTANCE_(scope, name, c_name)                            \
  template bool decode_cdr<::scope::name>(std::span<const std::byte>, ::scope::name&); \
  template std::vector<std::byte> encode_cdr<::scope::name>(const ::scope::name&);
BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_TRANSPORT_CDR_INSTANCE_)
#undef BOLTER_TRANSPORT_CDR_INSTANCE_

}  // namespace bolter::transport
