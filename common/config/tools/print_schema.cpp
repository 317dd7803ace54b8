// bolter-config-schema: prints the joint-parameter reference table (markdown) from the schema.
// `bolter-config-schema > common/config/PARAMETERS.md` regenerates the committed copy.
#include <cstdio>
#include <string_view>

#include "bolter/config/schema.hpp"

int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) != "markdown") {
    std::fprintf(stderr, "usage: %s [markdown]\n", argv[0]);
    return 2;
  }
  const std::string doc = bolter::config::schema_markdown();
  std::fwrite(doc.data(), 1, doc.size(), stdout);
  return 0;
}
