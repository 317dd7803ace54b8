#include "static_files.hpp"

#include <fmt/format.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>
#include <vector>

namespace bolter::bridge {

namespace fs = std::filesystem;

namespace {

StaticReply reply(int status, std::string text) {
  StaticReply r;
  r.status = status;
  r.body = std::move(text) + "\n";
  return r;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// %XX decoded once; nothing when an escape is malformed.
std::optional<std::string> percent_decoded(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    if (i + 2 >= s.size()) return std::nullopt;
    const int hi = hex_digit(s[i + 1]);
    const int lo = hex_digit(s[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return out;
}

bool inside(const fs::path& root, const fs::path& p) {
  // Both canonical: `p` is inside when `root` is a prefix of it, element by element.
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == p.end() || *r != *q) return false;
  return true;
}

}  // namespace

std::string_view content_type_of(const fs::path& file) {
  static const std::map<std::string, std::string_view> types = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".txt", "text/plain; charset=utf-8"},
      {".idl", "text/plain; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
  };
  const auto it = types.find(file.extension().string());
  return it == types.end() ? std::string_view("application/octet-stream") : it->second;
}

StaticReply StaticSite::get(std::string_view method, std::string_view target) const {
  if (method != "GET" && method != "HEAD")
    return reply(405, fmt::format("{} is not served here: GET the web HMI's files, or connect "
                                  "a WebSocket client (subprotocol foxglove.websocket.v1)",
                                  method));
  const std::string_view raw = target.substr(0, target.find_first_of("?#"));
  if (raw.empty() || raw.front() != '/')
    return reply(400, fmt::format("'{}' is not a path on this server (it must start with '/')",
                                  raw.substr(0, 200)));
  const auto decoded = percent_decoded(raw);
  if (!decoded) return reply(400, "the path has a malformed %-escape");
  std::string path = *decoded;
  if (path.find('\\') != std::string::npos || path.find('\0') != std::string::npos)
    return reply(400, "the path must not contain a backslash or NUL");
  std::vector<std::string> segments;
  std::stringstream parts(path.substr(1));
  for (std::string seg; std::getline(parts, seg, '/');) {
    if (seg == "." || seg == "..")
      return reply(400, fmt::format("the path must not contain '{}' segments", seg));
    if (!seg.empty()) segments.push_back(seg);
  }
  if (path.back() == '/') segments.push_back("index.html");
  std::string normal;
  for (const auto& seg : segments) normal += "/" + seg;

  if (const auto it = generated.find(normal); it != generated.end()) {
    StaticReply r;
    r.status = 200;
    r.content_type = std::string(content_type_of(normal));
    r.body = it->second;
    return r;
  }
  const auto not_found = [&] { return reply(404, fmt::format("{}: not found", normal)); };
  std::error_code ec;
  if (root.empty() || !fs::is_directory(root, ec))
    return reply(404, fmt::format("{}: not found (no web HMI installed with this bridge)", normal));
  const fs::path real_root = fs::canonical(root, ec);
  if (ec) return not_found();
  fs::path file = real_root;
  for (const auto& seg : segments) file /= seg;
  const fs::path real = fs::canonical(file, ec);  // every symlink resolved; fails when missing
  if (ec || !inside(real_root, real) || !fs::is_regular_file(real, ec)) return not_found();
  const auto size = fs::file_size(real, ec);
  if (ec) return not_found();
  if (size > kMaxStaticBytes)
    return reply(500, fmt::format("{}: {} bytes, more than this server serves ({})", normal, size,
                                  kMaxStaticBytes));
  std::ifstream in(real, std::ios::binary);
  StaticReply r;
  r.body.resize(size);
  if (!in.read(r.body.data(), static_cast<std::streamsize>(size)))
    return reply(500, fmt::format("{}: cannot read it", normal));
  r.status = 200;
  r.content_type = std::string(content_type_of(real));
  return r;
}

}  // namespace bolter::bridge
