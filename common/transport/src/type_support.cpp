// Type-erased support for every generated message class, built from the IDL's reflection
// (BOLTER_MSGS_FOR_EACH_STRUCT), so adding a struct to the IDL needs no change here.
#include <array>
#include <bit>
#include <cstring>
#include <string>
#include <type_traits>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <bolter/msgs/member_traits.hpp>
#include <bolter/transport/detail/endpoint_impl.hpp>
#include <bolter/transport/error.hpp>

#include "type_support_internal.hpp"

namespace bolter::transport::detail {
namespace {

using msgs::kIsArray;
using msgs::kIsFixedString;
using msgs::kIsVector;

// Walks received XCDR1 bytes by the IDL's reflection before the generated deserializer sees
// them: fastddsgen 2.3's code resizes a sequence to the length read off the wire before it reads
// the elements, so one corrupt or hostile sample with a length of 2^32 - 1 would make a reader
// allocate (or abort under a sanitizer) — found by tests/fuzz (msgs_cdr). The walk rejects a
// sequence longer than its IDL bound or than the bytes left, and any read past the end; it
// allocates nothing. Alignment counts from the end of the encapsulation header.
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

// Fast pass on every write: no strings, no allocation. Only when it finds a violation does
// BoundsChecker run to name the field (building paths per field cost ~0.7 us per sample, most
// of the transport's overhead over the raw vendor API; tools/bench/README.md).
struct WithinBounds {
  bool ok = true;

  template <class V>
  void operator()(const msgs::Field& field, const V& value) {
    if (ok) check(field.bound, value);
  }

  template <class V>
  void check(std::uint32_t bound, const V& value) {
    if constexpr (kIsVector<V>) {
      if (bound != 0 && value.size() > bound) {
        ok = false;
        return;
      }
      for (const auto& e : value) check(0, e);
    } else if constexpr (kIsArray<V>) {
      for (const auto& e : value) check(0, e);
    } else if constexpr (msgs::Message<V>) {
      msgs::StructTraits<V>::visit(value, *this);
    }
  }
};

// Finds the first bounded sequence longer than its IDL bound; returns its dotted path.
struct BoundsChecker {
  std::string path;
  std::string problem;

  template <class V>
  void operator()(const msgs::Field& field, const V& value) {
    if (!problem.empty()) return;
    check(std::string(path.empty() ? "" : path + ".") + std::string(field.name), field.bound,
          value);
  }

  template <class V>
  void check(const std::string& where, std::uint32_t bound, const V& value) {
    if constexpr (kIsVector<V>) {
      if (bound != 0 && value.size() > bound) {
        problem = where + " has " + std::to_string(value.size()) + " elements, its IDL bound is " +
                  std::to_string(bound);
        return;
      }
      for (const auto& e : value) check(where + "[]", 0, e);
    } else if constexpr (kIsArray<V>) {
      for (const auto& e : value) check(where + "[]", 0, e);
    } else if constexpr (msgs::Message<V>) {
      BoundsChecker inner{where, {}};
      msgs::StructTraits<V>::visit(value, inner);
      if (!inner.problem.empty()) problem = inner.problem;
    }
  }
};

template <class T>
void check_bounds(const T& sample) {
  WithinBounds fast;
  msgs::StructTraits<T>::visit(sample, fast);
  if (fast.ok) return;
  BoundsChecker checker{std::string(msgs::type_name<T>()), {}};
  msgs::StructTraits<T>::visit(sample, checker);
  if (!checker.problem.empty()) throw Error("sample exceeds its bounds: " + checker.problem);
}

template <class T>
void serialize(const void* p, std::vector<std::byte>& out) {
  const T& sample = *static_cast<const T*>(p);
  check_bounds<T>(sample);
  const std::size_t capacity = T::getCdrSerializedSize(sample) + kEncapsulationSize;
  out.assign(capacity, std::byte{0});  // zeroed, so padding bytes are deterministic
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(out.data()), capacity);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.serialize_encapsulation();
    sample.serialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    throw Error(std::string("cannot serialize ") + std::string(msgs::type_name<T>()) + ": " +
                e.what());
  }
  out.resize(cdr.getSerializedDataLength());
}

template <class T>
bool deserialize(const std::byte* data, std::size_t size, void* p) {
  // Only plain CDR (XCDR1) big or little endian: 00 00 / 00 01. Anything else is not ours.
  if (size < kEncapsulationSize || data[0] != std::byte{0} || std::to_integer<int>(data[1]) > 1)
    return false;
  {
    constexpr bool kHostLittle = std::endian::native == std::endian::little;
    const bool little = std::to_integer<int>(data[1]) == 1;
    static const T shape{};  // only its member types are used
    WireCheck check(data + kEncapsulationSize, size - kEncapsulationSize, little != kHostLittle);
    msgs::StructTraits<T>::visit(shape, check);
    if (!check.ok()) return false;
  }
  eprosima::fastcdr::FastBuffer buffer(const_cast<char*>(reinterpret_cast<const char*>(data)),
                                       size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    static_cast<T*>(p)->deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::bad_alloc&) {  // absurd sequence length in corrupt data
    return false;
  }
  return true;
}

template <class T>
TypeSupport make(const char* c_name) {
  return TypeSupport{
      msgs::StructTraits<T>::kTypeName.data(),
      c_name,
      msgs::StructTraits<T>::kKeyed,
      [] { return static_cast<void*>(new T()); },
      [](void* p) { delete static_cast<T*>(p); },
      [](const void* p) { check_bounds(*static_cast<const T*>(p)); },
      &serialize<T>,
      &deserialize<T>,
  };
}

}  // namespace

#define BOLTER_TRANSPORT_DEFINE_TYPE_SUPPORT_(scope, name, c_name)   \
  template <>                                                        \
  const TypeSupport& type_support<::scope::name>() {                 \
    static const TypeSupport support = make<::scope::name>(#c_name); \
    return support;                                                  \
  }
BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_TRANSPORT_DEFINE_TYPE_SUPPORT_)
#undef BOLTER_TRANSPORT_DEFINE_TYPE_SUPPORT_

const TypeSupport* find_type_support(std::string_view type_name) {
  static const std::array<const TypeSupport*, BOLTER_MSGS_STRUCT_COUNT> all = {
#define BOLTER_TRANSPORT_ENTRY_(scope, name, c_name) &type_support<::scope::name>(),
      BOLTER_MSGS_FOR_EACH_STRUCT(BOLTER_TRANSPORT_ENTRY_)
#undef BOLTER_TRANSPORT_ENTRY_
  };
  for (const TypeSupport* t : all)
    if (type_name == t->type_name) return t;
  return nullptr;
}

}  // namespace bolter::transport::detail
