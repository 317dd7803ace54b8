// Internal helpers shared by the backends.
#pragma once

#include <cstddef>

namespace bolter::transport::detail {

inline constexpr std::size_t kEncapsulationSize = 4;  // CDR encapsulation header, 00 01 00 00

}  // namespace bolter::transport::detail
