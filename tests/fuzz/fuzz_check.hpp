// What every fuzz target may do with bad input: return, or throw the parser's documented error
// type with a message. Anything else (another exception, a crash, a sanitizer report, a hang)
// is a finding: fuzz_fail() aborts so libFuzzer keeps the input.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

namespace bolter::fuzz {

[[noreturn]] inline void fail(std::string_view target, std::string_view what) {
  std::fprintf(stderr, "fuzz %.*s: %.*s\n", static_cast<int>(target.size()), target.data(),
               static_cast<int>(what.size()), what.data());
  std::abort();
}

// The documented error must say what is wrong.
inline void expect_message(std::string_view target, const std::exception& e) {
  if (std::string_view(e.what()).empty()) fail(target, "an error without a message");
}

}  // namespace bolter::fuzz
