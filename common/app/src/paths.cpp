#include "bolter/app/paths.hpp"

#include <fstream>
#include <string>

namespace bolter::app {
namespace fs = std::filesystem;

namespace {

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

Layout layout_of(const fs::path& executable) {
  const fs::path dir = fs::absolute(executable).lexically_normal().parent_path();
  Layout l;
  // Installed: PREFIX/bin/<exe> next to PREFIX/share/bolter.
  if (dir.filename() == "bin" && is_dir(dir.parent_path() / "share" / "bolter")) {
    const auto prefix = dir.parent_path();
    l.installed = true;
    l.bin_dir = dir;
    l.data_dir = prefix / "share" / "bolter";
    l.libexec_dir = prefix / "libexec" / "bolter";
    l.recorder_dds_config = l.data_dir / "dds" / "cyclonedds-recorder.xml";
    l.web_dir = l.data_dir / "web";
    return l;
  }
  // Build tree: the nearest parent with the marker CMake wrote.
  for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
    const auto marker = p / kBuildMarker;
    std::error_code ec;
    if (fs::is_regular_file(marker, ec)) {
      std::ifstream in(marker);
      std::string src;
      std::getline(in, src);
      src = trimmed(src);
      if (src.empty() || !is_dir(fs::path(src) / "deploy"))
        throw LayoutError(marker.string() + " names '" + src +
                          "' as the source tree, which has no deploy/ directory");
      l.bin_dir = p;
      l.data_dir = fs::path(src) / "deploy";
      l.libexec_dir = fs::path(src) / "tools";
      l.recorder_dds_config = fs::path(src) / "services/recorder/dds/cyclonedds-recorder.xml";
      l.web_dir = p / "web";
      return l;
    }
    if (p == p.root_path()) break;
  }
  throw LayoutError("cannot find bolter's files for " + executable.string() + ": neither " +
                    (dir.parent_path() / "share" / "bolter").string() +
                    " (installed) nor a build directory (a parent holding " + kBuildMarker +
                    ") exists");
}

const Layout& self() {
  static const Layout l = layout_of(fs::read_symlink("/proc/self/exe"));
  return l;
}

}  // namespace bolter::app
