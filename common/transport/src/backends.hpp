// Internal: the two backend factories (fast_backend.cpp, cyclone_backend.cpp).
#pragma once

#include <memory>
#include <string>

#include <bolter/transport/detail/endpoint_impl.hpp>
#include <bolter/transport/error.hpp>

namespace bolter::transport::detail {

struct BackendOptions {
  int domain;
  std::string name;
  std::string config_file;  // empty = vendor environment; otherwise an existing file
};

std::shared_ptr<ParticipantImpl> make_fast_participant(const BackendOptions& options);
std::shared_ptr<ParticipantImpl> make_cyclone_participant(const BackendOptions& options);

}  // namespace bolter::transport::detail
