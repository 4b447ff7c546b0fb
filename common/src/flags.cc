#include "haul/common/flags.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <utility>

namespace haul {
namespace {

// A value as an error message shows it: quoted, and cut when it is long (a 309-digit number).
std::string Quoted(const std::string& text) {
  if (text.size() <= 40) return "'" + text + "'";
  return "'" + text.substr(0, 32) + "...' (" + std::to_string(text.size()) + " characters)";
}

}  // namespace

bool ParseWhole(const std::string& text, const Bound& bound, long long* value, std::string* error) {
  const std::string want =
      "expected a whole number in " + DescribeBound(bound) + ", got " + Quoted(text);
  size_t digits = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  bool only_digits = text.size() > digits;
  for (size_t i = digits; i < text.size(); ++i) {
    only_digits = only_digits && std::isdigit(static_cast<unsigned char>(text[i]));
  }
  errno = 0;
  const long long v = only_digits ? std::strtoll(text.c_str(), nullptr, 10) : 0;
  if (!only_digits || errno == ERANGE || !InBound(static_cast<double>(v), bound)) {
    *error = want;
    return false;
  }
  *value = v;
  return true;
}

Flags::Flags(std::string program, std::string synopsis)
    : program_(std::move(program)), synopsis_(std::move(synopsis)) {}

Flags& Flags::Add(Flag flag) {
  flags_.push_back(std::move(flag));
  return *this;
}

Flags& Flags::Text(const std::string& name, const std::string& meta, std::string* out,
                   const std::string& help) {
  return Custom(name, meta, [out, meta](const std::string& v) {
    if (v.empty()) return "expected " + meta + ", got ''";
    *out = v;
    return std::string();
  }, help);
}

Flags& Flags::Texts(const std::string& name, const std::string& meta,
                    std::vector<std::string>* out, const std::string& help) {
  Custom(name, meta, [out, meta](const std::string& v) {
    if (v.empty()) return "expected " + meta + ", got ''";
    out->push_back(v);
    return std::string();
  }, help);
  flags_.back().repeatable = true;
  return *this;
}

Flags& Flags::Number(const std::string& name, const std::string& meta, double* out,
                     const Bound& bound, const std::string& help) {
  return Custom(name, meta, [out, bound](const std::string& v) {
    std::string error;
    if (ParseBounded(v, bound, out, &error)) return error;
    return "expected a number in " + DescribeBound(bound) + ", got " + Quoted(v);
  }, help);
}

Flags& Flags::Switch(const std::string& name, bool* out, const std::string& help) {
  return Add({name, "", help, [out](const std::string&) {
                *out = true;
                return std::string();
              }});
}

Flags& Flags::Custom(const std::string& name, const std::string& meta, Reader read,
                     const std::string& help) {
  return Add({name, meta, help, std::move(read)});
}

Flags& Flags::Require() {
  flags_.back().required = true;
  return *this;
}

Flags& Flags::Footer(const std::string& text) {
  footer_ += text;
  return *this;
}

Flags& Flags::Operands(const std::string& meta, std::vector<std::string>* out) {
  operands_meta_ = meta;
  operands_ = out;
  return *this;
}

Flags::Flag* Flags::Find(const std::string& name) {
  for (Flag& f : flags_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

void Flags::ReadOne(Flag* flag, const std::string& value) const {
  if (flag->given && !flag->repeatable) {
    throw UsageError(flag->name + ": given twice (the second time " + Quoted(value) + ")");
  }
  flag->given = true;
  const std::string error = flag->read(value);
  if (!error.empty()) throw UsageError(flag->name + ": " + error);
}

bool Flags::Parse(const std::vector<std::string>& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") return false;
  }
  for (Flag& f : flags_) f.given = false;
  for (size_t i = 0; i < args.size(); ++i) {
    Flag* flag = Find(args[i]);
    if (flag == nullptr && operands_ != nullptr && args[i].rfind("--", 0) != 0) {
      operands_->push_back(args[i]);
      continue;
    }
    if (flag == nullptr) throw UsageError("unknown flag '" + args[i] + "'");
    if (!flag->meta.empty() && i + 1 >= args.size()) {
      throw UsageError(flag->name + ": missing value (" + flag->meta + ")");
    }
    ReadOne(flag, flag->meta.empty() ? std::string() : args[++i]);
  }
  for (const Flag& f : flags_) {
    if (f.required && !f.given) throw UsageError(f.name + " " + f.meta + " is required");
  }
  return true;
}

bool Flags::Given(const std::string& name) const {
  for (const Flag& f : flags_) {
    if (f.name == name) return f.given;
  }
  return false;
}

std::string Flags::Usage() const {
  std::string text = "usage: " + program_ + " " + synopsis_ + "\n";
  size_t width = 0;
  for (const Flag& f : flags_) width = std::max(width, f.name.size() + 1 + f.meta.size());
  for (const Flag& f : flags_) {
    std::string left = f.name + (f.meta.empty() ? "" : " " + f.meta);
    left.resize(width, ' ');
    std::string help = f.help;
    for (size_t at = help.find('\n'); at != std::string::npos; at = help.find('\n', at + 1)) {
      help.insert(at + 1, std::string(width + 4, ' '));
    }
    text += "  " + left + "  " + help + "\n";
  }
  text += "  --help" + std::string(width > 6 ? width - 6 : 0, ' ') + "  this text\n";
  return text + footer_;
}

}  // namespace haul
