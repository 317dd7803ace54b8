#pragma once

#include <stdexcept>

namespace bolter::transport {

// Every failure of the transport (bad vendor/profile/topic name, rejected configuration file,
// vendor call failing) is reported as an Error whose message names what was wrong.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A reliable writer's history stayed full of samples not yet acknowledged for the whole
// blocking time (100 ms), so the sample was not written. Only keep-all writers meet this (a
// keep-last writer drops its oldest sample instead); it is back-pressure from a slow reader, and
// writing the same sample again later is the remedy.
class WriteTimeout : public Error {
 public:
  using Error::Error;
};

}  // namespace bolter::transport
