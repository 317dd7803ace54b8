// The operator-goal language: every line is a goal, an error with a message, or nothing (blank
// or comment); a goal's canonical text parses back to the same goal and is a fixed point.
#include <bolter/goals/scenario_line.hpp>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"

namespace bg = bolter::goals;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> joints = {"boom_lift", "boom_swing", "boom_extend",
                                           "feed",      "roll",       "tilt"};
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    const bg::LineResult r = bg::parse_scenario_line(line, joints);
    if (r.line) {
      const std::string canonical = bg::format(*r.line);
      const bg::LineResult again = bg::parse_scenario_line(canonical);
      if (!again.line) bolter::fuzz::fail("goals", "a canonical line does not parse");
      if (!(*again.line == *r.line))
        bolter::fuzz::fail("goals", "a canonical line reads back changed");
      if (bg::format(*again.line) != canonical) bolter::fuzz::fail("goals", "not a fixed point");
    } else if (r.error.empty() && !bg::split_words(line).empty()) {
      bolter::fuzz::fail("goals", "a line that is neither a goal nor an error");
    }
    // The same words as a bare goal (the console's form).
    const bg::GoalResult g = bg::parse(line, joints);
    if (g.goal && !(bg::parse(bg::format(*g.goal)).goal == g.goal))
      bolter::fuzz::fail("goals", "a canonical goal reads back changed");
    if (!g.goal && g.error.empty()) bolter::fuzz::fail("goals", "an error without a message");
    if (end == text.size()) break;
    pos = end + 1;
  }
  return 0;
}
