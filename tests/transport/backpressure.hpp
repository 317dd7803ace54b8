#pragma once
// The back-pressure modes of bolter-transport-peer (backpressure_peer.cpp says what they check).
#include <bolter/transport/participant.hpp>

#include <string>

namespace bolter::transport::testing {

int backpressure_writer(const ParticipantOptions& dds, const std::string& ready,
                        const std::string& wait, const std::string& blocked,
                        const std::string& count_file);
int backpressure_sink(const ParticipantOptions& dds, const std::string& ready,
                      const std::string& count_file);

}  // namespace bolter::transport::testing
