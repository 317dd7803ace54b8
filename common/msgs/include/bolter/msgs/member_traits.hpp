// What a field visitor (StructTraits<T>::visit) needs to tell the member types of the
// fastddsgen classes apart: sequences are std::vector, arrays std::array, and strings inside a
// sequence eprosima's fixed_string. One definition for the transport, the recorder and the
// test sample generator.
#pragma once

#include <array>
#include <cstddef>
#include <fastrtps/utils/fixed_size_string.hpp>
#include <vector>

namespace bolter::msgs {

template <class>
inline constexpr bool kIsVector = false;
template <class E, class A>
inline constexpr bool kIsVector<std::vector<E, A>> = true;

template <class>
inline constexpr bool kIsArray = false;
template <class E, std::size_t N>
inline constexpr bool kIsArray<std::array<E, N>> = true;

template <class>
inline constexpr bool kIsFixedString = false;
template <std::size_t N>
inline constexpr bool kIsFixedString<eprosima::fastrtps::fixed_string<N>> = true;

}  // namespace bolter::msgs
