#include "flags.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace haul::bench {
namespace {

// The items of a comma-separated list, or the error.
std::string Split(const std::string& text, std::vector<std::string>* items) {
  items->clear();
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (item.empty()) return "expected a comma-separated list, got an empty item in '" + text + "'";
    items->push_back(item);
  }
  if (items->empty() || text.back() == ',') {
    return "expected a comma-separated list, got '" + text + "'";
  }
  return "";
}

}  // namespace

Flags::Reader CountList(std::vector<int>* out) {
  return [out](const std::string& text) {
    std::vector<std::string> items;
    std::string error = Split(text, &items);
    out->clear();
    for (size_t i = 0; i < items.size() && error.empty(); ++i) {
      long long v = 0;
      if (ParseWhole(items[i], kCount, &v, &error)) out->push_back(static_cast<int>(v));
    }
    return error;
  };
}

Flags::Reader NameList(std::vector<std::string>* out) {
  return [out](const std::string& text) { return Split(text, out); };
}

void WriteTextFile(const std::string& flag, const std::string& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
  if (!file) throw std::runtime_error("cannot write " + flag + " file '" + path + "'");
}

}  // namespace haul::bench

namespace haul::bench {

void ParseCommand(Flags* flags, const std::vector<std::string>& args) {
  flags->Parse(std::vector<std::string>(args.begin() + (args.empty() ? 0 : 1), args.end()));
}

}  // namespace haul::bench
