#include <bolter/transport/error.hpp>
#include <bolter/transport/fault_injection.hpp>
#include <charconv>
#include <cmath>

namespace bolter::transport {
namespace {

// SplitMix64: a well-mixed 64-bit hash of a counter (no state shared between threads).
std::uint64_t mix(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

}  // namespace

std::vector<DropRule> parse_drop_rules(std::string_view spec) {
  std::vector<DropRule> rules;
  while (!trim(spec).empty()) {
    const auto comma = spec.find(',');
    const std::string_view entry = trim(spec.substr(0, comma));
    spec = comma == std::string_view::npos ? std::string_view{} : spec.substr(comma + 1);
    const auto bad = [&](const std::string& why) {
      return Error("BOLTER_FAULT_DROP: '" + std::string(entry) + "': " + why +
                   " (expected TOPIC=FRACTION, FRACTION in [0, 1])");
    };
    const auto eq = entry.find('=');
    if (eq == std::string_view::npos) throw bad("no '='");
    DropRule r;
    std::string_view topic = trim(entry.substr(0, eq));
    if (!topic.empty() && topic.back() == '*') {
      r.prefix = true;
      topic.remove_suffix(1);
    }
    if (topic.empty()) throw bad("no topic");
    r.topic = std::string(topic);
    const std::string_view value = trim(entry.substr(eq + 1));
    const auto [end, err] = std::from_chars(value.data(), value.data() + value.size(), r.fraction);
    if (err != std::errc{} || end != value.data() + value.size()) throw bad("not a number");
    if (!std::isfinite(r.fraction) || r.fraction < 0.0 || r.fraction > 1.0)
      throw bad("out of range");
    rules.push_back(std::move(r));
  }
  return rules;
}

std::optional<double> drop_fraction(const std::vector<DropRule>& rules, std::string_view topic) {
  for (const DropRule& r : rules)
    if (r.prefix ? topic.starts_with(r.topic) : topic == r.topic) return r.fraction;
  return std::nullopt;
}

DropFilter::DropFilter(double fraction, std::uint64_t seed) noexcept
    : fraction_(fraction), seed_(seed) {}

bool DropFilter::drop() noexcept {
  const std::uint64_t n = arrivals_.fetch_add(1, std::memory_order_relaxed);
  // The top 53 bits as a uniform double in [0, 1).
  const double u = static_cast<double>(mix(seed_ ^ mix(n)) >> 11) * 0x1.0p-53;
  if (u >= fraction_) return false;
  dropped_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

}  // namespace bolter::transport
