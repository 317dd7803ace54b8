// The plant emulator's per-tick CSV as the launcher reads it back for its step metrics
// (bolter::launcher::read_recording, then segment_metrics and format_metrics).
// Bad input: std::runtime_error with a message naming the file.
#include <unistd.h>
#include <bolter/launcher/metrics.hpp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "fuzz_check.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path file = [] {
    std::atexit([] {
      std::error_code ec;
      fs::remove(
          fs::temp_directory_path() / ("bolter-fuzz-plant-" + std::to_string(::getpid()) + ".csv"),
          ec);
    });
    return fs::temp_directory_path() / ("bolter-fuzz-plant-" + std::to_string(::getpid()) + ".csv");
  }();
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const auto rec = bolter::launcher::read_recording(file);
    if (rec.has("t_s")) {
      const auto segs = bolter::launcher::segment_metrics(rec, {0.0, 0.05}, {"a", "b"});
      (void)bolter::launcher::format_metrics(segs);
    }
  } catch (const std::runtime_error& e) {
    bolter::fuzz::expect_message("plant_csv", e);
  }
  return 0;
}
