#include <bolter/transport/error.hpp>
#include <bolter/transport/vendor.hpp>

#include <charconv>
#include <cstdlib>
#include <string>

namespace bolter::transport {

Vendor parse_vendor(std::string_view name) {
  if (name == "fast") return Vendor::kFast;
  if (name == "cyclone") return Vendor::kCyclone;
  throw Error("unknown DDS vendor '" + std::string(name) + "' (expected 'fast' or 'cyclone')");
}

std::string_view to_string(Vendor vendor) { return vendor == Vendor::kFast ? "fast" : "cyclone"; }

int parse_domain(std::string_view text) {
  constexpr int kMaxDomain = 232;  // highest id whose RTPS ports (7400 + 250 d + ...) fit 16 bits
  int value = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value < 0 ||
      value > kMaxDomain)
    throw Error("invalid DDS domain id '" + std::string(text) + "' (expected an integer 0.." +
                std::to_string(kMaxDomain) + ")");
  return value;
}

Vendor default_vendor() {
  const char* env = std::getenv(std::string(kVendorEnv).c_str());
  if (env == nullptr || *env == '\0') return Vendor::kCyclone;
  try {
    return parse_vendor(env);
  } catch (const Error& e) {
    throw Error(std::string(kVendorEnv) + ": " + e.what());
  }
}

int default_domain() {
  const char* env = std::getenv(std::string(kDomainEnv).c_str());
  if (env == nullptr || *env == '\0') return 0;
  try {
    return parse_domain(env);
  } catch (const Error& e) {
    throw Error(std::string(kDomainEnv) + ": " + e.what());
  }
}

}  // namespace bolter::transport
