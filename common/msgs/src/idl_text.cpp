#include "bolter/msgs/idl_text.hpp"

#include <regex>
#include <set>
#include <vector>

namespace bolter::msgs {
namespace generated {
extern const std::string_view kIdlSource;
extern const std::string_view kSoftwareVersion;
}  // namespace generated

std::string_view idl_source() { return generated::kIdlSource; }
std::string_view software_version() { return generated::kSoftwareVersion; }

namespace {

// The text of "struct Name { ... };" or "enum Name { ... };" (with a preceding annotation),
// found by brace matching; empty if absent.
std::string definition_of(const std::string& idl, const std::string& kind,
                          const std::string& name) {
  const std::regex head("(@\\w+\\s+)*" + kind + "\\s+" + name + "\\s*\\{");
  std::smatch m;
  if (!std::regex_search(idl, m, head)) return {};
  const auto start = static_cast<std::size_t>(m.position(0));
  int depth = 0;
  for (std::size_t i = start; i < idl.size(); ++i) {
    if (idl[i] == '{') ++depth;
    if (idl[i] == '}' && --depth == 0) {
      const auto semi = idl.find(';', i);
      return idl.substr(start, (semi == std::string::npos ? i : semi) - start + 1);
    }
  }
  return {};
}

std::vector<std::string> declared(const std::string& idl, const std::string& kind) {
  std::vector<std::string> out;
  const std::regex decl(kind + "\\s+(\\w+)\\s*\\{");
  for (auto it = std::sregex_iterator(idl.begin(), idl.end(), decl); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1].str());
  return out;
}

void collect(const std::string& idl, const std::string& text, std::set<std::string>& seen,
             std::string& out) {
  for (const char* kind : {"enum", "struct"}) {
    for (const auto& name : declared(idl, kind)) {
      if (seen.count(name)) continue;
      if (!std::regex_search(text, std::regex("\\b" + name + "\\b"))) continue;
      seen.insert(name);
      const auto def = definition_of(idl, kind, name);
      collect(idl, def, seen, out);  // what it uses comes first
      out += "  " + def + "\n";
    }
  }
}

}  // namespace

std::string idl_definition(std::string_view type_name) {
  const std::string idl(idl_source());
  std::vector<std::string> scopes;
  std::string rest(type_name);
  for (std::size_t pos; (pos = rest.find("::")) != std::string::npos;) {
    scopes.push_back(rest.substr(0, pos));
    rest = rest.substr(pos + 2);
  }
  const auto def = definition_of(idl, "struct", rest);
  if (def.empty()) return {};
  std::set<std::string> seen{rest};
  std::string body;
  collect(idl, def.substr(def.find('{')), seen, body);
  body += "  " + def + "\n";
  std::string out;
  for (const auto& s : scopes) out += "module " + s + " { ";
  out += "\n" + body;
  for (std::size_t i = 0; i < scopes.size(); ++i) out += "}; ";
  return out + "\n";
}

}  // namespace bolter::msgs
