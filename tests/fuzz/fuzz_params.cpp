// The per-joint parameter file parser (deploy/params/*.yaml): a parameter set, or ConfigError.
#include <yaml-cpp/exceptions.h>
#include <bolter/config/params.hpp>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)bolter::config::parse_params(text, "fuzz.yaml");
  } catch (const bolter::config::ConfigError& e) {
    bolter::fuzz::expect_message("params", e);
  } catch (const YAML::Exception& e) {
    bolter::fuzz::fail("params", std::string("a raw yaml-cpp error escaped: ") + e.what());
  }
  return 0;
}
