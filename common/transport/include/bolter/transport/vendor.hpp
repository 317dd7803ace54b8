#pragma once

#include <string_view>

namespace bolter::transport {

// The DDS implementation a participant runs on. Both interoperate on the wire (same type
// names, same XCDR1 bytes), so any process may pick either at run time.
enum class Vendor { kFast, kCyclone };

// "fast" -> kFast, "cyclone" -> kCyclone; anything else throws Error naming the input.
Vendor parse_vendor(std::string_view name);
std::string_view to_string(Vendor vendor);

// Environment defaults used when an option is not given on the command line:
// BOLTER_DDS_VENDOR (default "cyclone") and BOLTER_DDS_DOMAIN (default 0, range 0..232).
// A malformed value throws Error naming the variable.
inline constexpr std::string_view kVendorEnv = "BOLTER_DDS_VENDOR";
inline constexpr std::string_view kDomainEnv = "BOLTER_DDS_DOMAIN";
Vendor default_vendor();
int default_domain();

// Parses a domain id ("0".."232", the RTPS port formula's range); throws Error otherwise.
int parse_domain(std::string_view text);

}  // namespace bolter::transport
