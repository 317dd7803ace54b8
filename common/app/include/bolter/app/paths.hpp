#pragma once
// Where the project's files are, found from the running executable (/proc/self/exe), so that no
// source or build path is compiled into a shipped binary:
//   installed   PREFIX/bin/<exe>: data in PREFIX/share/bolter (the deploy/ tree and the
//               recorder's DDS file, the web HMI in web/), helpers in PREFIX/libexec/bolter
//               (bolter-isolated);
//   build tree  <build>/.../<exe>: the nearest parent holding the file kBuildMarker (CMake
//               writes it into the build directory's root) names the source tree, whose deploy/
//               and tools/ are used; the web HMI is built into <build>/web.
#include <filesystem>
#include <stdexcept>

namespace bolter::app {

// Written by CMake into the build directory's root; its content is the source directory.
inline constexpr const char* kBuildMarker = "bolter-source-dir";

struct LayoutError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Layout {
  bool installed = false;
  // Where the service binaries are: PREFIX/bin, or the build directory's root (they are a
  // few levels below it there).
  std::filesystem::path bin_dir;
  std::filesystem::path data_dir;             // PREFIX/share/bolter | <source>/deploy
  std::filesystem::path libexec_dir;          // PREFIX/libexec/bolter | <source>/tools
  std::filesystem::path recorder_dds_config;  // the recorder's Cyclone configuration
  std::filesystem::path web_dir;              // PREFIX/share/bolter/web | <build>/web (the HMI)

  std::filesystem::path isolated() const { return libexec_dir / "bolter-isolated"; }
};

// The layout `executable` belongs to. Throws LayoutError naming where it looked.
Layout layout_of(const std::filesystem::path& executable);
// layout_of(/proc/self/exe), computed once.
const Layout& self();

}  // namespace bolter::app
