#pragma once
// Command-line flag parsing shared by haul-bench's commands.

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace haul::bench {

// A usage error: reported with the usage hint and exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParsedFlags {
  std::map<std::string, std::string> values;
  std::set<std::string> switches;

  bool Has(const std::string& flag) const { return values.count(flag) != 0; }
  std::string ValueOr(const std::string& flag, const std::string& fallback) const;
};

// Accepts "--flag value" for `valued` flags and "--flag" for `switches`, from args[first] on.
// Throws UsageError for an unknown flag or a missing value.
ParsedFlags ParseFlags(const std::vector<std::string>& args, size_t first,
                       const std::set<std::string>& valued, const std::set<std::string>& switches);

// A whole number >= 1 (<= 1e8); `fallback` when the flag is absent. Throws UsageError.
int ParseCount(const ParsedFlags& flags, const std::string& flag, int fallback);

// A comma-separated list of whole numbers >= 1 ("4,8,16"); `fallback` when absent.
std::vector<int> ParseCountList(const ParsedFlags& flags, const std::string& flag,
                                const std::vector<int>& fallback);

// A comma-separated list of names ("fg,mpc-c-g"); `fallback` when absent.
std::vector<std::string> ParseNameList(const ParsedFlags& flags, const std::string& flag,
                                       const std::vector<std::string>& fallback);

// Writes `text` to `path`; throws std::runtime_error naming the flag and the file.
void WriteTextFile(const std::string& flag, const std::string& path, const std::string& text);

}  // namespace haul::bench
