#pragma once
// The bridge's plain HTTP side (a request without WebSocket upgrade): the web HMI's static
// files from one directory, and a few documents the bridge generates (the HMI's configuration).
// No network and no DDS here: the server hands in the request's method and target and writes
// the reply.
//
// Rules: GET and HEAD only (405 otherwise). The target's path is percent-decoded once; "/" and
// a path ending in "/" mean its index.html. Refused with 400: a target that is not an origin
// path ("/..."), a segment "." or "..", a backslash or NUL. Then the file must be a regular file
// inside the root once every symlink is resolved (a symlink pointing out of the root is 404,
// like a file that does not exist), at most kMaxStaticBytes.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

namespace bolter::bridge {

inline constexpr std::size_t kMaxStaticBytes = 16u << 20;

struct StaticReply {
  int status = 404;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
};

struct StaticSite {
  // The directory served; empty or missing: only `generated` is served.
  std::filesystem::path root;
  // Documents by path ("/config.json" -> its text), served before the root's files.
  std::map<std::string, std::string> generated;

  StaticReply get(std::string_view method, std::string_view target) const;
};

// The Content-Type of a file name by its extension (application/octet-stream when unknown).
std::string_view content_type_of(const std::filesystem::path& file);

}  // namespace bolter::bridge
