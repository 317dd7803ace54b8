#pragma once
// The IDL the messages were generated from (idl/bolter.idl, embedded at build time), so that a
// recording carries the definition of every type it holds and stays readable by humans and
// other tools when the IDL changes.
#include <string>
#include <string_view>

namespace bolter::recorder {

// The whole IDL file of this build.
std::string_view idl_source();

// The IDL text of one struct ("bolter::msg::JointState"), preceded by the definitions it uses
// (nested structs, enums), inside its modules; empty if the IDL has no such struct.
std::string idl_definition(std::string_view type_name);

// This build's `git describe --always --dirty` (taken when CMake configured the build).
std::string_view software_version();

}  // namespace bolter::recorder
