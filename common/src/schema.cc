#include "haul/common/schema.h"

namespace haul {
namespace {

// Text as a Markdown table cell shows it: <id> is not a tag, | is not a column.
std::string Escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '|') {
      out += "\\|";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string MarkdownTable(const std::vector<FieldDoc>& rows) {
  std::string text = "| key | type | range | default | meaning |\n|---|---|---|---|---|\n";
  for (const FieldDoc& r : rows) {
    auto cell = [](const std::string& s) {
      if (s == "required") return std::string("**required**");
      return s.empty() ? std::string() : "`" + s + "`";
    };
    text += "| `" + r.key + "` | " + r.type + " | " + Escaped(r.range) + " | " + cell(r.fallback) +
            " | " + Escaped(r.doc) + " |\n";
  }
  return text;
}

}  // namespace haul
