#include "bolter/app/run_names.hpp"

#include <gtest/gtest.h>

namespace {

using bolter::app::StampResolution;
using bolter::app::utc_stamp;
using std::chrono::milliseconds;
using std::chrono::seconds;

// 2026-12-19 19:35:12 UTC is 1797708912 s after the epoch (Python:
// datetime(2026, 12, 19, 19, 35, 12, tzinfo=timezone.utc).timestamp()).
const std::chrono::system_clock::time_point kT{seconds(1797708912)};

TEST(UtcStamp, IsIso8601BasicFormatInUtc) {
  EXPECT_EQ(utc_stamp(kT, StampResolution::kSeconds), "20261219T193512Z");
  EXPECT_EQ(utc_stamp(kT + milliseconds(376), StampResolution::kMilliseconds),
            "20261219T193512.376Z");
}

TEST(UtcStamp, MillisecondsArePaddedAndTheSecondsStampTruncatesThem) {
  EXPECT_EQ(utc_stamp(kT + milliseconds(7), StampResolution::kMilliseconds),
            "20261219T193512.007Z");
  EXPECT_EQ(utc_stamp(kT + milliseconds(999), StampResolution::kSeconds), "20261219T193512Z");
}

}  // namespace
