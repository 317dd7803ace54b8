// Tests of the generated reflection (bolter/msgs/reflection.hpp) and the sample generator.
//
// The strongest check: an independent XCDR1 encoder written here against the CDR rules, fed
// only by the reflection visitor, must produce exactly the bytes fastddsgen's own serializer
// produces, for many generated samples of every type. If the visitor skipped, reordered or
// mis-typed a member, or the generator left a field untouched, the bytes would differ.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <bolter/msgs.hpp>
#include <bolter/msgs/testing/sample_generator.hpp>

namespace {

using bolter::msgs::Field;
using bolter::msgs::StructTraits;
namespace testing_ns = bolter::msgs::testing;

constexpr int kSeedsPerType = 200;

static_assert(std::endian::native == std::endian::little, "the oracle writes host order");

// XCDR1 (classic CDR) little endian, after a 00 01 00 00 header: every primitive is aligned to
// its own size counted from the end of the header; bool is 1 byte; enums are uint32; strings
// are uint32 length (including the terminating NUL) + bytes + NUL; sequences are uint32 count
// + elements; arrays are their elements; structs are their members in order.
class CdrOracle {
 public:
  CdrOracle() : out_{std::byte{0}, std::byte{1}, std::byte{0}, std::byte{0}} {}
  const std::vector<std::byte>& bytes() const { return out_; }

  template <class V>
  void operator()(const Field&, const V& value) {
    encode(value);
  }

  template <class V>
  void encode(const V& v) {
    if constexpr (std::is_same_v<V, bool>) {
      primitive(static_cast<std::uint8_t>(v ? 1 : 0));
    } else if constexpr (std::is_enum_v<V>) {
      primitive(static_cast<std::uint32_t>(v));
    } else if constexpr (std::is_arithmetic_v<V>) {
      primitive(v);
    } else if constexpr (testing_ns::detail::kIsFixedString<V>) {
      string(v.c_str());
    } else if constexpr (std::is_same_v<V, std::string>) {
      string(v.c_str());
    } else if constexpr (testing_ns::detail::kIsArray<V>) {
      for (const auto& e : v) encode(e);
    } else if constexpr (testing_ns::detail::kIsVector<V>) {
      primitive(static_cast<std::uint32_t>(v.size()));
      for (const auto& e : v) encode(e);
    } else {
      StructTraits<V>::visit(v, *this);
    }
  }

 private:
  template <class P>
  void primitive(P value) {
    while ((out_.size() - 4) % sizeof(P) != 0) out_.push_back(std::byte{0});
    const auto* p = reinterpret_cast<const std::byte*>(&value);
    out_.insert(out_.end(), p, p + sizeof(P));
  }
  void string(const char* s) {
    const std::size_t n = std::strlen(s);
    primitive(static_cast<std::uint32_t>(n + 1));
    const auto* p = reinterpret_cast<const std::byte*>(s);
    out_.insert(out_.end(), p, p + n + 1);
  }
  std::vector<std::byte> out_;
};

template <class T>
std::vector<std::byte> fastcdr_bytes(const T& sample) {
  const std::size_t capacity = T::getCdrSerializedSize(sample) + 4;
  std::vector<std::byte> buf(capacity, std::byte{0});
  eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(buf.data()), capacity);
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  sample.serialize(cdr);
  buf.resize(cdr.getSerializedDataLength());
  return buf;
}

template <class T>
std::vector<std::byte> oracle_bytes(const T& sample) {
  CdrOracle oracle;
  StructTraits<T>::visit(sample, oracle);
  return oracle.bytes();
}

template <class T>
class EveryMessage : public ::testing::Test {};

template <class L>
struct ToGtest;
template <class... T>
struct ToGtest<bolter::msgs::TypeList<T...>> {
  using type = ::testing::Types<T...>;
};
using AllMessages = ToGtest<bolter::msgs::AllStructs>::type;

class TypeNames {
 public:
  template <class T>
  static std::string GetName(int) {
    const std::string_view n = StructTraits<T>::kTypeName;
    return std::string(n.substr(n.rfind(':') + 1));
  }
};
TYPED_TEST_SUITE(EveryMessage, AllMessages, TypeNames);

TYPED_TEST(EveryMessage, VisitorEncodesTheSameBytesAsFastddsgen) {
  {
    for (int seed = 0; seed < kSeedsPerType; ++seed) {
      const auto sample = testing_ns::make_sample<TypeParam>(seed, 1 + seed % 6);
      ASSERT_EQ(oracle_bytes(sample), fastcdr_bytes(sample)) << "seed " << seed;
    }
  }
}

TYPED_TEST(EveryMessage, GeneratorIsDeterministicAndSeedsDiffer) {
  {
    std::set<std::vector<std::byte>> distinct;
    for (int seed = 0; seed < kSeedsPerType; ++seed) {
      const auto a = testing_ns::make_sample<TypeParam>(seed, 3);
      const auto b = testing_ns::make_sample<TypeParam>(seed, 3);
      ASSERT_EQ(fastcdr_bytes(a), fastcdr_bytes(b)) << "seed " << seed;
      distinct.insert(fastcdr_bytes(a));
    }
    // A generator ignoring its seed gives 1 distinct sample. Collisions are possible (the
    // small SampleHeader draws half its integers from {min, max, 0}), so ask for half.
    EXPECT_GE(distinct.size(), static_cast<std::size_t>(kSeedsPerType / 2));
  }
}

// Checks that over the seeds every member of the type takes at least two different values,
// i.e. the generator really fills each field (the oracle test alone would pass for a
// generator that leaves a field at its default).
struct ValueSpread {
  std::vector<std::set<std::vector<std::byte>>> per_field;
  std::size_t index = 0;
  template <class V>
  void operator()(const Field&, const V& value) {
    CdrOracle o;
    o.encode(value);
    if (per_field.size() <= index) per_field.resize(index + 1);
    per_field[index++].insert(o.bytes());
  }
};

TYPED_TEST(EveryMessage, GeneratorVariesEveryNonKeyMember) {
  {
    ValueSpread spread;
    for (int seed = 0; seed < kSeedsPerType; ++seed) {
      spread.index = 0;
      const auto sample = testing_ns::make_sample<TypeParam>(seed, 1);
      StructTraits<TypeParam>::visit(sample, spread);
    }
    std::size_t i = 0;
    const auto any = testing_ns::make_sample<TypeParam>(0, 1);
    StructTraits<TypeParam>::visit(any, [&](const Field& f, const auto&) {
      if (!f.key)
        EXPECT_GE(spread.per_field[i].size(), 2u) << f.name;
      else  // keys come from `instance`, fixed at 1 here
        EXPECT_EQ(spread.per_field[i].size(), 1u) << f.name;
      ++i;
    });
    EXPECT_EQ(i, StructTraits<TypeParam>::kFieldCount);
  }
}

TEST(Reflection, KeyFlagsFollowTheIdl) {
  // idl/bolter.idl: JointState and Heartbeat carry an @key member; ArmState and OperatorGoal
  // carry none (one sample holds all joints / goals are not per joint).
  EXPECT_TRUE(bolter::msgs::is_keyed<bolter::msg::JointState>());
  EXPECT_TRUE(bolter::msgs::is_keyed<bolter::msg::Heartbeat>());
  EXPECT_FALSE(bolter::msgs::is_keyed<bolter::msg::ArmState>());
  EXPECT_FALSE(bolter::msgs::is_keyed<bolter::msg::OperatorGoal>());
}

TEST(Reflection, TypeNamesAreScopedAndUnique) {
  std::set<std::string_view> names(bolter::msgs::kStructTypeNames.begin(),
                                   bolter::msgs::kStructTypeNames.end());
  EXPECT_EQ(names.size(), bolter::msgs::kStructTypeNames.size());
  for (std::string_view n : names) EXPECT_EQ(n.rfind("bolter::msg::", 0), 0u) << n;
  EXPECT_EQ(bolter::msgs::type_name<bolter::msg::JointState>(), "bolter::msg::JointState");
}

TEST(Reflection, KeyedSamplesTakeTheirKeyFromTheInstance) {
  // The generator sets numeric keys to the instance number and string keys to "instance-<n>".
  constexpr std::uint32_t kInstance = 5;
  EXPECT_EQ(testing_ns::make_sample<bolter::msg::JointState>(1, kInstance).joint(), kInstance);
  EXPECT_EQ(std::string(testing_ns::make_sample<bolter::msg::Heartbeat>(1, kInstance).service()),
            "instance-5");
}

}  // namespace

TEST(Reflection, EnumShortNamesDropTheSharedPrefix) {
  // idl/bolter.idl: enum ControllerMode { MODE_UNCONFIGURED, ..., MODE_FAULT } and
  // enum HealthLevel { HEALTH_OK, HEALTH_WARN, ... }: the names without "MODE_" / "HEALTH_".
  EXPECT_EQ(bolter::msgs::enum_short_name(bolter::msg::MODE_FAULT), "FAULT");
  EXPECT_EQ(bolter::msgs::enum_short_name(bolter::msg::MODE_UNCONFIGURED), "UNCONFIGURED");
  EXPECT_EQ(bolter::msgs::enum_short_name(bolter::msg::HEALTH_WARN), "WARN");
  EXPECT_EQ(bolter::msgs::enum_short_name(bolter::msg::GOAL_STOPPED), "STOPPED");
  // A value the IDL does not have (a newer peer's) is shown as unknown, not out of bounds.
  EXPECT_EQ(bolter::msgs::enum_short_name(static_cast<bolter::msg::ControllerMode>(5)), "?");
}
