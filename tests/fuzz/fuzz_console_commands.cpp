// The console's command-file parser: commands, or errors as "NAME:LINE: message"; it never
// throws, and every error names its line.
#include <bolter/console/commands.hpp>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto parsed = bolter::console::parse_commands(text, "fuzz.txt");
  for (const auto& e : parsed.errors)
    if (e.rfind("fuzz.txt:", 0) != 0) bolter::fuzz::fail("console", "an error without its place");
  return 0;
}
