#include "bolter/app/run_names.hpp"

#include <fmt/format.h>

#include <ctime>

namespace bolter::app {

std::string utc_stamp(std::chrono::system_clock::time_point t, StampResolution resolution) {
  const std::time_t secs = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  ::gmtime_r(&secs, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%S", &tm);
  if (resolution == StampResolution::kSeconds) return fmt::format("{}Z", buf);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() % 1000;
  return fmt::format("{}.{:03d}Z", buf, ms);
}

}  // namespace bolter::app
