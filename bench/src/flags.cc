#include "flags.h"

#include <fstream>
#include <sstream>

namespace haul::bench {
namespace {

int ParseWhole(const std::string& flag, const std::string& text) {
  size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || value < 1 || value > 100000000) {
    throw UsageError(flag + " expects a whole number >= 1, got '" + text + "'");
  }
  return static_cast<int>(value);
}

std::vector<std::string> Split(const std::string& flag, const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (item.empty()) throw UsageError(flag + " has an empty item in '" + text + "'");
    out.push_back(item);
  }
  if (out.empty()) throw UsageError(flag + " expects a comma-separated list, got '" + text + "'");
  return out;
}

}  // namespace

std::string ParsedFlags::ValueOr(const std::string& flag, const std::string& fallback) const {
  const auto it = values.find(flag);
  return it == values.end() ? fallback : it->second;
}

ParsedFlags ParseFlags(const std::vector<std::string>& args, size_t first,
                       const std::set<std::string>& valued, const std::set<std::string>& switches) {
  ParsedFlags parsed;
  for (size_t i = first; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (switches.count(flag) != 0) {
      parsed.switches.insert(flag);
    } else if (valued.count(flag) != 0) {
      if (i + 1 >= args.size()) throw UsageError(flag + " needs a value");
      parsed.values[flag] = args[++i];
    } else {
      throw UsageError("unknown flag '" + flag + "'");
    }
  }
  return parsed;
}

int ParseCount(const ParsedFlags& flags, const std::string& flag, int fallback) {
  const auto it = flags.values.find(flag);
  return it == flags.values.end() ? fallback : ParseWhole(flag, it->second);
}

std::vector<int> ParseCountList(const ParsedFlags& flags, const std::string& flag,
                                const std::vector<int>& fallback) {
  const auto it = flags.values.find(flag);
  if (it == flags.values.end()) return fallback;
  std::vector<int> out;
  for (const std::string& item : Split(flag, it->second)) out.push_back(ParseWhole(flag, item));
  return out;
}

std::vector<std::string> ParseNameList(const ParsedFlags& flags, const std::string& flag,
                                       const std::vector<std::string>& fallback) {
  const auto it = flags.values.find(flag);
  return it == flags.values.end() ? fallback : Split(flag, it->second);
}

void WriteTextFile(const std::string& flag, const std::string& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
  if (!file) throw std::runtime_error("cannot write " + flag + " file '" + path + "'");
}

}  // namespace haul::bench
