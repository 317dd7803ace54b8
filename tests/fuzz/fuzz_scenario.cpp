// The launcher's scenario parser (deploy/scenarios/*.txt): a scenario, or ScenarioError.
#include <bolter/launcher/scenario.hpp>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)bolter::launcher::parse_scenario(text, "fuzz.txt");
  } catch (const bolter::launcher::ScenarioError& e) {
    bolter::fuzz::expect_message("scenario", e);
  }
  return 0;
}
