#pragma once
// The IDL the messages were generated from (idl/bolter.idl, embedded at build time): the one
// declaration of "the schema of a topic" (the `omgidl` text of its type), which a recording
// carries for every type it holds (so it stays readable when the IDL changes) and the Foxglove
// bridge advertises with every channel.
#include <string>
#include <string_view>

namespace bolter::msgs {

// The whole IDL file of this build.
std::string_view idl_source();

// The IDL text of one struct ("bolter::msg::JointState"), preceded by the definitions it uses
// (nested structs, enums), inside its modules; empty if the IDL has no such struct.
std::string idl_definition(std::string_view type_name);

// This build's `git describe --always --dirty` (taken when CMake configured the build).
std::string_view software_version();

}  // namespace bolter::msgs
