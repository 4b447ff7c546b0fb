#pragma once
// What haul-bench's commands add to the flag table (haul/common/flags.h): lists of counts and
// names, and the files they write.

#include <string>
#include <vector>

#include "haul/common/bounds.h"
#include "haul/common/flags.h"

namespace haul::bench {

// A whole number of runs, repeats, steps or robots: >= 1 and small enough to finish.
inline constexpr Bound kCount{1.0, 1e8, ""};

// Reads a comma-separated list of whole numbers in kCount ("4,8,16") into `out`.
Flags::Reader CountList(std::vector<int>* out);

// Reads a comma-separated list of names ("fg,mpc-c-g") into `out`.
Flags::Reader NameList(std::vector<std::string>* out);

// Writes `text` to `path`; throws std::runtime_error naming the flag and the file.
void WriteTextFile(const std::string& flag, const std::string& path, const std::string& text);

}  // namespace haul::bench

namespace haul::bench {

// Reads a command's flags: `args` is the command line after the program name, args[0] the
// command ("run"). --help was answered before. Throws UsageError.
void ParseCommand(Flags* flags, const std::vector<std::string>& args);

}  // namespace haul::bench
