#pragma once
// Names of a run's files and directories from the time it started: ISO 8601 basic format in UTC
// (20261219T193512Z, or 20261219T193512.376Z), which sorts by time and holds no ':'. The
// launcher names its run directories runs/<deployment>-<stamp>/, the recorder its --out-dir files
// run-<stamp>.bag, each with a -2, -3 ... suffix when the name is taken.
#include <chrono>
#include <string>

namespace bolter::app {

enum class StampResolution { kSeconds, kMilliseconds };

std::string utc_stamp(std::chrono::system_clock::time_point t, StampResolution resolution);

}  // namespace bolter::app
