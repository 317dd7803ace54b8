#pragma once

#include <stdexcept>

namespace bolter::transport {

// Every failure of the transport (bad vendor/profile/topic name, rejected configuration file,
// vendor call failing) is reported as an Error whose message names what was wrong.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace bolter::transport
