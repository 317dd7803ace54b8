#include "cli_support.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace bolter::bag::cli {

using namespace std::chrono_literals;

Progress progress_printer(const std::string& what, bool enabled) {
  if (!enabled) return {};
  const bool tty = ::isatty(2) != 0;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [what, tty, last](std::uint64_t done, std::uint64_t total) {
    const auto now = std::chrono::steady_clock::now();
    const bool end = total != 0 && done >= total;
    if (!end && now - *last < (tty ? 200ms : 1s)) return;
    *last = now;
    const std::string line =
        total ? fmt::format("{}: {}/{} ({:.0f} %)", what, done, total,
                            100.0 * static_cast<double>(done) / static_cast<double>(total))
              : fmt::format("{}: {}", what, done);
    std::cerr << (tty ? "\r" : "") << line << (tty && !end ? "" : "\n") << std::flush;
  };
}

fs::path self_binary() {
  std::error_code ec;
  auto self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("bolter-bag") : self;
}

std::string sibling_binary(const fs::path& build_relative, const std::string& name) {
  std::error_code ec;
  const auto self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const auto& sibling : {self.parent_path().parent_path().parent_path() / build_relative,
                                self.parent_path() / name})
      if (fs::exists(sibling)) return sibling.string();
  }
  return name;
}

}  // namespace bolter::bag::cli
