#pragma once
// Reading configuration files with errors a person can act on.
//
// Every error names the file, the key path and the bad value, e.g.
//   team.yaml: robots[2].wheel_radius_m: expected a positive number, got -0.03
// A YamlNode is a cheap view (it shares the parsed document); copy it freely.

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "haul/common/bounds.h"

namespace YAML {
class Node;
}

namespace haul {

// Thrown for any problem in a configuration or scenario file.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A path named inside a file, resolved against that file's folder: ("cfg/team.yaml",
// "../dds/p.xml") -> "cfg/../dds/p.xml". Absolute and empty paths are returned as they are.
std::string ResolveRelativeTo(const std::string& base_file, const std::string& path);

// The text of a configuration file. Throws ConfigError naming the file when it is missing,
// unreadable or a directory.
std::string ReadConfigFile(const std::string& file_path);

class YamlNode {
 public:
  // Parses a file. Throws ConfigError for a missing or unreadable file, an empty file, or a
  // YAML syntax error (with line and column). The root must be a map.
  static YamlNode LoadFile(const std::string& file_path);
  // Parses text; `source_name` stands in for the file name in messages.
  static YamlNode LoadString(const std::string& text, const std::string& source_name);

  const std::string& source() const { return source_; }
  // "robots[2].wheel_radius_m"; empty at the root.
  const std::string& key_path() const { return key_path_; }

  bool IsMap() const;
  bool IsSequence() const;
  bool IsScalar() const;
  bool IsNull() const;
  bool Has(const std::string& key) const;

  // Throws unless this node is a map whose keys are all in `allowed`; also rejects keys
  // that appear twice.
  void ExpectKeys(std::initializer_list<const char*> allowed) const;
  void ExpectKeys(const std::vector<std::string>& allowed) const;
  void ExpectMap() const;
  void ExpectSequence() const;

  // The child at `key`; throws "missing required key" when absent.
  YamlNode Child(const std::string& key) const;
  std::optional<YamlNode> OptionalChild(const std::string& key) const;
  // The keys of a map node, in the file's order (throws unless a map; refuses repeated keys).
  std::vector<std::string> Keys() const;
  // Elements of a sequence node (throws unless a sequence).
  std::vector<YamlNode> Elements() const;

  // Scalar conversions of this node. Numbers must be finite (NaN and inf are rejected).
  double AsNumber() const;
  double AsPositiveNumber() const;
  double AsNonNegativeNumber() const;
  int64_t AsInteger() const;
  bool AsBool() const;
  std::string AsString() const;  // non-empty string
  std::vector<double> AsNumbers(size_t expected_count) const;
  // A number within `bound` (haul/common/bounds.h), else "expected 0.001..1 m, got 1e+39".
  double AsBounded(const Bound& bound) const;
  // A list of numbers, each within its own bound ({kPositionM, kPositionM, kAngleRad} for a
  // pose): "expected a list of 3 numbers" for another shape, else as AsBounded per element.
  std::vector<double> AsBoundedNumbers(std::initializer_list<Bound> per_element) const;
  // An integer within `bound`, else "expected an integer in 1..1000 robots, got 1.5".
  int64_t AsBoundedInteger(const Bound& bound) const;

  // Shorthands for a child of a map.
  double Number(const std::string& key) const { return Child(key).AsNumber(); }
  double PositiveNumber(const std::string& key) const { return Child(key).AsPositiveNumber(); }
  double NumberOr(const std::string& key, double fallback) const;
  double PositiveNumberOr(const std::string& key, double fallback) const;
  double NonNegativeNumberOr(const std::string& key, double fallback) const;
  int64_t IntegerOr(const std::string& key, int64_t fallback) const;
  bool BoolOr(const std::string& key, bool fallback) const;
  double Bounded(const std::string& key, const Bound& bound) const {
    return Child(key).AsBounded(bound);
  }
  double BoundedOr(const std::string& key, const Bound& bound, double fallback) const;
  std::string String(const std::string& key) const { return Child(key).AsString(); }
  std::string StringOr(const std::string& key, const std::string& fallback) const;

  // The text of a scalar as written (may be empty); throws unless a scalar.
  std::string Scalar() const;
  // The raw text of a scalar, or "a map" / "a sequence" / "null": what goes after "got".
  std::string Describe() const;
  // Throws ConfigError("<source>: <key_path>: <what>").
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  YamlNode(std::shared_ptr<const YAML::Node> node, std::string source, std::string key_path);
  std::string ChildPath(const std::string& key) const;

  std::shared_ptr<const YAML::Node> node_;
  std::string source_;
  std::string key_path_;
};

}  // namespace haul
