#pragma once
// A fresh directory under the system's temporary directory for one test, removed with all it
// holds when the test ends (its prefix says whose it is), and a file written into it.
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace bolter::testing {

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix = "bolter-test") {
    std::string t = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp " + t + " failed");
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  // `text` as the file `relative` (its directories made), byte for byte; its path.
  std::filesystem::path write(const std::filesystem::path& relative,
                              const std::string& text) const {
    const auto p = path / relative;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

}  // namespace bolter::testing
