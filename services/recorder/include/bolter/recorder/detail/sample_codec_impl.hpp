// Internal: template definitions of sample_codec.hpp.
#pragma once

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <new>

namespace bolter::recorder {

inline constexpr std::size_t kEncapsulationBytes = 4;

template <msgs::Message T>
bool decode(std::span<const std::byte> cdr, T& out) {
  // Plain CDR (XCDR1), either endianness: 00 00 / 00 01. Anything else is not a bolter sample.
  if (cdr.size() < kEncapsulationBytes || cdr[0] != std::byte{0} ||
      std::to_integer<int>(cdr[1]) > 1)
    return false;
  eprosima::fastcdr::FastBuffer buffer(const_cast<char*>(reinterpret_cast<const char*>(cdr.data())),
                                       cdr.size());
  eprosima::fastcdr::Cdr reader(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                                eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    reader.read_encapsulation();
    out.deserialize(reader);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::bad_alloc&) {  // absurd sequence length in corrupt data
    return false;
  }
  return true;
}

template <msgs::Message T>
std::vector<std::byte> encode(const T& sample) {
  const std::size_t capacity = T::getCdrSerializedSize(sample) + kEncapsulationBytes;
  std::vector<std::byte> out(capacity, std::byte{0});  // zeroed padding: equal samples, equal bytes
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(out.data()), capacity);
  eprosima::fastcdr::Cdr writer(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                                eprosima::fastcdr::Cdr::DDS_CDR);
  writer.serialize_encapsulation();
  sample.serialize(writer);
  out.resize(writer.getSerializedDataLength());
  return out;
}

}  // namespace bolter::recorder
