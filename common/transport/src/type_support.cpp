// Type-erased support for every generated message class, built from the IDL's reflection
// (BOLTER_MSGS_FOR_EACH_STRUCT), so adding a struct to the IDL needs no change here.
#include <array>
#include <string>
#include <type_traits>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <bolter/msgs/member_traits.hpp>
#include <bolter/transport/cdr.hpp>
#include <bolter/transport/detail/endpoint_impl.hpp>
#include <bolter/transport/error.hpp>

#include "type_support_internal.hpp"

namespace bolter::transport::detail {
namespace {

using msgs::kIsArray;
using msgs::kIsVector;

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

// Received bytes go through the one checked decoder (cdr.hpp), as the recorder's do.
template <class T>
bool deserialize(const std::byte* data, std::size_t size, void* p) {
  return decode_cdr({data, size}, *static_cast<T*>(p));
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
