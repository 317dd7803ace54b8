// The plant file parser (common/plant, YAML plant files): a plant, or std::invalid_argument /
// std::runtime_error naming the problem; never a raw yaml-cpp exception.
#include <yaml-cpp/exceptions.h>
#include <bolter/plant/hydraulic_params.hpp>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)bolter::plant::parse_plant_yaml(text);
  } catch (const YAML::Exception& e) {
    bolter::fuzz::fail("plant_yaml", std::string("a raw yaml-cpp error escaped: ") + e.what());
  } catch (const std::invalid_argument& e) {
    bolter::fuzz::expect_message("plant_yaml", e);
  } catch (const std::runtime_error& e) {
    bolter::fuzz::expect_message("plant_yaml", e);
  }
  return 0;
}
