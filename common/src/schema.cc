#include "haul/common/schema.h"

namespace haul {

std::string MarkdownTable(const std::vector<FieldDoc>& rows) {
  std::string text = "| key | type | range | default | meaning |\n|---|---|---|---|---|\n";
  for (const FieldDoc& r : rows) {
    auto cell = [](const std::string& s) { return s.empty() ? std::string() : "`" + s + "`"; };
    text += "| `" + r.key + "` | " + r.type + " | " + r.range + " | " + cell(r.fallback) + " | " +
            r.doc + " |\n";
  }
  return text;
}

}  // namespace haul
