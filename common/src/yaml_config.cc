#include "haul/common/yaml_config.h"

#include <algorithm>

#include <yaml-cpp/yaml.h>

#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace haul {
namespace {

bool IsBlank(const std::string& text) {
  for (char c : text) {
    if (c == '#') return false;  // a comment-only file is still "empty", handled below
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

// Line ends that are a CR alone (classic Mac OS): yaml-cpp reads the whole file as one line.
bool HasCrOnlyLineEnds(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) return true;
  }
  return false;
}

}  // namespace

std::string ResolveRelativeTo(const std::string& base_file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const size_t slash = base_file.find_last_of('/');
  return slash == std::string::npos ? path : base_file.substr(0, slash + 1) + path;
}

YamlNode::YamlNode(std::shared_ptr<const YAML::Node> node, std::string source, std::string key_path)
    : node_(std::move(node)), source_(std::move(source)), key_path_(std::move(key_path)) {}

YamlNode YamlNode::LoadString(const std::string& text, const std::string& source_name) {
  if (HasCrOnlyLineEnds(text)) {
    throw ConfigError(source_name +
                      ": has line ends that are a carriage return alone (CR, classic Mac OS); "
                      "save it with LF (or CRLF) line ends");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    if (e.msg == "bad file") {  // what yaml-cpp says about nesting beyond its recursion limit
      throw ConfigError(source_name +
                        ": cannot be read as YAML: nested too deeply (yaml-cpp: bad file)");
    }
    std::ostringstream msg;
    msg << source_name << ": YAML syntax error at line " << e.mark.line + 1 << ", column "
        << e.mark.column + 1 << ": " << e.msg;
    throw ConfigError(msg.str());
  }
  if (IsBlank(text) || root.IsNull()) throw ConfigError(source_name + ": file is empty");
  YamlNode node(std::make_shared<const YAML::Node>(root), source_name, "");
  if (!node.IsMap()) node.Fail("expected a map at the top level, got " + node.Describe());
  return node;
}

std::string ReadConfigFile(const std::string& file_path) {
  struct stat info {};
  if (::stat(file_path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) {
    throw ConfigError(file_path + ": is a directory, expected a YAML file");
  }
  std::ifstream in(file_path);
  if (!in) throw ConfigError(file_path + ": cannot open file (does it exist and is it readable?)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(file_path + ": cannot read file");
  return text.str();
}

YamlNode YamlNode::LoadFile(const std::string& file_path) {
  return LoadString(ReadConfigFile(file_path), file_path);
}

bool YamlNode::IsMap() const { return node_->IsMap(); }
bool YamlNode::IsSequence() const { return node_->IsSequence(); }
bool YamlNode::IsScalar() const { return node_->IsScalar(); }
bool YamlNode::IsNull() const { return node_->IsNull(); }

bool YamlNode::Has(const std::string& key) const {
  return node_->IsMap() && static_cast<bool>((*node_)[key]);
}

std::string YamlNode::ChildPath(const std::string& key) const {
  return key_path_.empty() ? key : key_path_ + "." + key;
}

void YamlNode::Fail(const std::string& what) const {
  throw ConfigError(source_ + ": " + (key_path_.empty() ? std::string("(top level)") : key_path_) +
                    ": " + what);
}

std::string YamlNode::Describe() const {
  if (!node_->IsDefined() || node_->IsNull()) return "null";
  if (node_->IsMap()) return "a map";
  if (node_->IsSequence()) return "a sequence";
  const std::string& s = node_->Scalar();
  if (s.empty()) return "an empty string";
  // A number written with hundreds of digits is shown in short form ("1e+308").
  double value = 0.0;
  if (s.size() > 24 && YAML::convert<double>::decode(*node_, value)) return ShortNumber(value);
  if (s.size() > 80)
    return "'" + s.substr(0, 60) + "...' (" + std::to_string(s.size()) + " characters)";
  return s;
}

void YamlNode::ExpectMap() const {
  if (!IsMap()) Fail("expected a map, got " + Describe());
}

void YamlNode::ExpectSequence() const {
  if (!IsSequence()) Fail("expected a sequence, got " + Describe());
}

void YamlNode::ExpectKeys(std::initializer_list<const char*> allowed) const {
  ExpectKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlNode::ExpectKeys(const std::vector<std::string>& allowed) const {
  ExpectMap();
  std::set<std::string> seen;
  for (const auto& kv : *node_) {
    const std::string key = kv.first.as<std::string>("");
    if (!seen.insert(key).second) {
      YamlNode(std::make_shared<const YAML::Node>(kv.second), source_, ChildPath(key))
          .Fail("duplicate key");
    }
    bool known = false;
    for (const std::string& a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      YamlNode(std::make_shared<const YAML::Node>(kv.second), source_, ChildPath(key))
          .Fail("unknown key (allowed here: " + list + ")");
    }
  }
}

YamlNode YamlNode::Child(const std::string& key) const {
  ExpectMap();
  const YAML::Node child = (*node_)[key];
  if (!child) {
    YamlNode(node_, source_, ChildPath(key)).Fail("missing required key");
  }
  return YamlNode(std::make_shared<const YAML::Node>(child), source_, ChildPath(key));
}

std::optional<YamlNode> YamlNode::OptionalChild(const std::string& key) const {
  ExpectMap();
  if (!Has(key)) return std::nullopt;
  return Child(key);
}

std::vector<std::string> YamlNode::Keys() const {
  ExpectMap();
  std::vector<std::string> keys;
  for (const auto& kv : *node_) {
    const std::string key = kv.first.as<std::string>("");
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) Child(key).Fail("duplicate key");
    keys.push_back(key);
  }
  return keys;
}

std::vector<YamlNode> YamlNode::Elements() const {
  ExpectSequence();
  std::vector<YamlNode> out;
  out.reserve(node_->size());
  for (size_t i = 0; i < node_->size(); ++i) {
    out.push_back(YamlNode(std::make_shared<const YAML::Node>((*node_)[i]), source_,
                           key_path_ + "[" + std::to_string(i) + "]"));
  }
  return out;
}

double YamlNode::AsNumber() const {
  if (!IsScalar()) Fail("expected a number, got " + Describe());
  double value = 0.0;
  if (!YAML::convert<double>::decode(*node_, value)) {
    Fail("expected a number, got " + Describe());
  }
  if (!std::isfinite(value)) Fail("expected a finite number, got " + Describe());
  return value;
}

double YamlNode::AsPositiveNumber() const {
  if (!IsScalar()) Fail("expected a positive number, got " + Describe());
  double value = 0.0;
  if (!YAML::convert<double>::decode(*node_, value) || !std::isfinite(value) || value <= 0.0) {
    Fail("expected a positive number, got " + Describe());
  }
  return value;
}

double YamlNode::AsNonNegativeNumber() const {
  if (!IsScalar()) Fail("expected a non-negative number, got " + Describe());
  double value = 0.0;
  if (!YAML::convert<double>::decode(*node_, value) || !std::isfinite(value) || value < 0.0) {
    Fail("expected a non-negative number, got " + Describe());
  }
  return value;
}

int64_t YamlNode::AsInteger() const {
  long long value = 0;
  if (!IsScalar() || !YAML::convert<long long>::decode(*node_, value)) {
    Fail("expected an integer, got " + Describe());
  }
  return static_cast<int64_t>(value);
}

bool YamlNode::AsBool() const {
  bool value = false;
  if (!IsScalar() || !YAML::convert<bool>::decode(*node_, value)) {
    Fail("expected true or false, got " + Describe());
  }
  return value;
}

std::string YamlNode::Scalar() const {
  if (!IsScalar()) Fail("expected a number or a text, got " + Describe());
  return node_->Scalar();
}

std::string YamlNode::AsString() const {
  if (!IsScalar() || node_->Scalar().empty())
    Fail("expected a non-empty string, got " + Describe());
  return node_->Scalar();
}

double YamlNode::AsBounded(const Bound& bound) const {
  double value = 0.0;
  if (!IsScalar() || !YAML::convert<double>::decode(*node_, value)) {
    Fail("expected a number in " + DescribeBound(bound) + ", got " + Describe());
  }
  const std::string error = BoundError(value, bound);
  if (!error.empty()) Fail(error);
  return value;
}

std::vector<double> YamlNode::AsBoundedNumbers(std::initializer_list<Bound> per_element) const {
  AsNumbers(per_element.size());  // the shape first
  const std::vector<YamlNode> elements = Elements();
  std::vector<double> out;
  for (const Bound& bound : per_element) out.push_back(elements[out.size()].AsBounded(bound));
  return out;
}

int64_t YamlNode::AsBoundedInteger(const Bound& bound) const {
  long long value = 0;
  if (!IsScalar() || !YAML::convert<long long>::decode(*node_, value)) {
    Fail("expected an integer in " + DescribeBound(bound) + ", got " + Describe());
  }
  const std::string error = BoundError(static_cast<double>(value), bound);
  if (!error.empty()) Fail(error);
  return static_cast<int64_t>(value);
}

std::vector<double> YamlNode::AsNumbers(size_t expected_count) const {
  if (!IsSequence() || node_->size() != expected_count) {
    Fail("expected a list of " + std::to_string(expected_count) + " numbers, got " + Describe() +
         (IsSequence() ? " of " + std::to_string(node_->size()) : std::string()));
  }
  std::vector<double> out;
  for (const YamlNode& e : Elements()) out.push_back(e.AsNumber());
  return out;
}

double YamlNode::NumberOr(const std::string& key, double fallback) const {
  return Has(key) ? Number(key) : fallback;
}
double YamlNode::BoundedOr(const std::string& key, const Bound& bound, double fallback) const {
  return Has(key) ? Child(key).AsBounded(bound) : fallback;
}
double YamlNode::PositiveNumberOr(const std::string& key, double fallback) const {
  return Has(key) ? PositiveNumber(key) : fallback;
}
double YamlNode::NonNegativeNumberOr(const std::string& key, double fallback) const {
  return Has(key) ? Child(key).AsNonNegativeNumber() : fallback;
}
int64_t YamlNode::IntegerOr(const std::string& key, int64_t fallback) const {
  return Has(key) ? Child(key).AsInteger() : fallback;
}
bool YamlNode::BoolOr(const std::string& key, bool fallback) const {
  return Has(key) ? Child(key).AsBool() : fallback;
}
std::string YamlNode::StringOr(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

}  // namespace haul
