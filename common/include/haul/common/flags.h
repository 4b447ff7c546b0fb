#pragma once
// The command-line flags of every haul executable and test peer, in one typed table. The table
// reads argv, checks every value (numbers against their haul::Bound, whole numbers, required
// flags, unknown flags) and writes the usage text; an error names the flag and the value:
//   --domain: expected a whole number in 0..232, got '1.5'
//
//   int robot = 0;
//   std::string config;
//   haul::Flags flags("haul-agent", "--config FILE --robot ID [--can BUS]");
//   flags.Text("--config", "FILE", &config, "team file (deploy/config/team.yaml)").Require()
//       .Integer("--robot", "ID", &robot, haul::bounds::kRobotId, "this robot's id").Require();
//   if (!flags.Parse(args)) { print flags.Usage(); }   // --help: false; bad input: UsageError
//
// Flags take their value as the next argument ("--robot 3"); a switch takes none. Parse() is
// testable: it throws, never exits. haul::RunMain (process.h) turns the throw into exit 2.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "haul/common/bounds.h"

namespace haul {

// A bad command line: the message names the flag and the value. Exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Whole numbers as Flags::Integer reads them: false, with `error` set ("expected a whole number
// in 0..232, got '1.5'"), when `text` is not one within `bound`.
bool ParseWhole(const std::string& text, const Bound& bound, long long* value, std::string* error);


class Flags {
 public:
  // Reads one value; returns "" when it is good, else what is wrong with it ("expected
  // V_MPS,W_RADPS, got 'x'"); the table puts the flag's name in front.
  using Reader = std::function<std::string(const std::string& value)>;

  // `program` starts every message ("haul-planner"); `synopsis` follows "usage: PROGRAM " (lines
  // after the first are printed as given, for programs with several forms).
  Flags(std::string program, std::string synopsis);

  // A non-empty text (file, bus, name).
  Flags& Text(const std::string& name, const std::string& meta, std::string* out,
              const std::string& help);
  // A text that may be given more than once; every value in order.
  Flags& Texts(const std::string& name, const std::string& meta, std::vector<std::string>* out,
               const std::string& help);
  // A finite number within `bound` ("expected a number in 0.001..1e+06 s, got 'x'").
  Flags& Number(const std::string& name, const std::string& meta, double* out, const Bound& bound,
                const std::string& help);
  // A whole number (digits, optional sign; no '.', no exponent) within `bound`, into an integer
  // of any width (the bound must fit it).
  template <class I>
  Flags& Integer(const std::string& name, const std::string& meta, I* out, const Bound& bound,
                 const std::string& help) {
    return Custom(name, meta, [out, bound](const std::string& v) {
      long long whole = 0;
      std::string error;
      if (ParseWhole(v, bound, &whole, &error)) *out = static_cast<I>(whole);
      return error;
    }, help);
  }
  // A flag without a value.
  Flags& Switch(const std::string& name, bool* out, const std::string& help);
  // Any other value, read by `read`.
  Flags& Custom(const std::string& name, const std::string& meta, Reader read,
                const std::string& help);
  // The last flag added must be given.
  Flags& Require();
  // Paragraphs printed after the flags (exit status, examples).
  Flags& Footer(const std::string& text);
  // Accepts arguments that are not flags (in order, into `out`) instead of refusing them.
  Flags& Operands(const std::string& meta, std::vector<std::string>* out);

  // Reads `args` (argv without the program name). False when --help or -h is among them
  // (nothing is checked then); true when every flag was read. Throws UsageError otherwise.
  bool Parse(const std::vector<std::string>& args);
  // True when the flag was on the command line of the last Parse().
  bool Given(const std::string& name) const;

  const std::string& program() const { return program_; }
  std::string Usage() const;

 private:
  struct Flag {
    std::string name;
    std::string meta;  // empty: a switch
    std::string help;
    Reader read;
    bool required = false;
    bool repeatable = false;
    bool given = false;
  };
  Flags& Add(Flag flag);
  Flag* Find(const std::string& name);
  void ReadOne(Flag* flag, const std::string& value) const;

  std::string program_;
  std::string synopsis_;
  std::string footer_;
  std::string operands_meta_;
  std::vector<std::string>* operands_ = nullptr;
  std::vector<Flag> flags_;
};

}  // namespace haul
