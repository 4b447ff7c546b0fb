#pragma once
// One schema per config file: a table of fields (key, member, type, bound with its unit,
// default, meaning) that is at once the list of allowed keys, the reader, the defaults (the
// struct's member initialisers, printed from a default-made T), the bounds check of a config
// made in code, and the documentation table. A key is spelled once.
//
//   Schema<AgentSettings> agent;
//   agent.Number("control_rate_hz", &AgentSettings::control_rate_hz, bounds::kAgentRateHz,
//                "motor command rate")
//       .Bool("lock_memory", &AgentSettings::lock_memory, "mlockall at start");
//   AgentSettings a = agent.Read(node);        // ConfigError naming the file, key and value
//   std::string e = agent.CheckBounds(a);      // "control_rate_hz: expected 10..1000 Hz, got 0"
//
// Checks between keys stay in each loader's Validate().

#include <cstdint>
#include <functional>
#include <type_traits>
#include <utility>
#include <memory>
#include <string>
#include <vector>

#include "haul/common/bounds.h"
#include "haul/common/names.h"
#include "haul/common/yaml_config.h"

namespace haul {

enum class Need { kOptional, kRequired };

// One row of a schema's documentation table.
struct FieldDoc {
  std::string key;       // "robots[].agent.control_rate_hz"
  std::string type;      // "number", "integer", "bool", "text", "one of", "section", "list"
  std::string range;     // "10..1000 Hz", "stop, replan, wait"
  std::string fallback;  // the default ("50"), "required", or "" when none applies
  std::string doc;
};

// The documentation rows as a Markdown table.
std::string MarkdownTable(const std::vector<FieldDoc>& rows);

// Where a field lives in T: a member pointer (&Robot::gear_ratio) or a callable from T& to the
// member's reference ([](Scenario& s) -> double& { return s.task.time_step_s; }).
template <class T, class F>
decltype(auto) FieldOf(F at, T& t) {
  return std::invoke(at, t);
}
// Reading a field of a const T (defaults, bounds checks): the accessor only reads it.
template <class T, class F>
decltype(auto) FieldOf(F at, const T& t) {
  return std::invoke(at, const_cast<T&>(t));
}

template <class T>
class Schema {
 public:
  using Reader = std::function<void(const YamlNode& value, T* out)>;
  // For a T made in code: "" or what is wrong ("expected 10..1000 Hz, got 0"), with the key
  // path below this field ("" for the field itself).
  using Checker = std::function<std::string(const T& value, std::string* key)>;
  using Documenter = std::function<void(const std::string& key, std::vector<FieldDoc>* rows)>;

  // A finite number within `bound`.
  template <class F>
  Schema& Number(const char* key, F m, const Bound& bound, const char* doc,
                 Need need = Need::kOptional) {
    Field f = Base(key, need, "number", DescribeBound(bound), ShortNumber(FieldOf(m, T{})), doc);
    f.read = [m, bound](const YamlNode& n, T* t) { FieldOf(m, *t) = n.AsBounded(bound); };
    f.check = [m, bound](const T& t, std::string*) { return BoundError(FieldOf(m, t), bound); };
    return Add(std::move(f));
  }

  // A whole number within `bound`, into an integer member of any width.
  template <class F>
  Schema& Integer(const char* key, F m, const Bound& bound, const char* doc,
                  Need need = Need::kOptional) {
    using I = std::decay_t<decltype(FieldOf(m, std::declval<T&>()))>;
    Field f = Base(key, need, "integer", DescribeBound(bound),
                   ShortNumber(static_cast<double>(FieldOf(m, T{}))), doc);
    f.read = [m, bound](const YamlNode& n, T* t) {
      FieldOf(m, *t) = static_cast<I>(n.AsBoundedInteger(bound));
    };
    f.check = [m, bound](const T& t, std::string*) {
      return BoundError(static_cast<double>(FieldOf(m, t)), bound);
    };
    return Add(std::move(f));
  }

  template <class F>
  Schema& Bool(const char* key, F m, const char* doc) {
    Field f = Base(key, Need::kOptional, "bool", "true, false",
                   FieldOf(m, T{}) ? "true" : "false", doc);
    f.read = [m](const YamlNode& n, T* t) { FieldOf(m, *t) = n.AsBool(); };
    return Add(std::move(f));
  }

  // A non-empty text.
  template <class F>
  Schema& Text(const char* key, F m, const char* doc, Need need = Need::kOptional) {
    Field f = Base(key, need, "text", "", FieldOf(m, T{}), doc);
    f.read = [m](const YamlNode& n, T* t) { FieldOf(m, *t) = n.AsString(); };
    return Add(std::move(f));
  }

  // One of the names of `table`: "expected one of stop, replan, wait, got 'halt'".
  template <class E, size_t N, class F>
  Schema& Enum(const char* key, F m, const NamedValue<E> (&table)[N], const char* doc,
               Need need = Need::kOptional) {
    Field f = Base(key, need, "one of", KnownNames(table),
                   std::string(NameOf(table, static_cast<E>(FieldOf(m, T{})))), doc);
    f.read = [m, &table](const YamlNode& n, T* t) {
      if (!FindValue(table, n.AsString(), &FieldOf(m, *t))) {
        n.Fail("expected one of " + KnownNames(table) + ", got " + n.Describe());
      }
    };
    return Add(std::move(f));
  }

  // A map read by `sub` into a member. `defaults` (optional) documents what its keys default to
  // when another field sets them before this one is read ("the preset's"), in place of the
  // struct's initialisers.
  template <class U, class F>
  Schema& Section(const char* key, F m, const Schema<U>& sub, const char* doc,
                  Need need = Need::kOptional, const char* defaults = nullptr) {
    auto shared = std::make_shared<const Schema<U>>(sub);
    Field f = Base(key, need, "section", "", "", doc);
    f.read = [m, shared](const YamlNode& n, T* t) { shared->ReadInto(n, &FieldOf(m, *t)); };
    f.check = [m, shared](const T& t, std::string* at) {
      std::string below;
      const std::string error = shared->FirstError(FieldOf(m, t), &below);
      *at = "." + below;
      return error;
    };
    f.document = [shared, defaults](const std::string& k, std::vector<FieldDoc>* rows) {
      const size_t first = rows->size();
      shared->Document(k + ".", rows);
      for (size_t i = first; defaults != nullptr && i < rows->size(); ++i) {
        (*rows)[i].fallback = defaults;
      }
    };
    return Add(std::move(f));
  }

  // A list of maps, each read by `sub`.
  template <class U, class F>
  Schema& List(const char* key, F m, const Schema<U>& sub, const char* doc,
               Need need = Need::kOptional) {
    auto shared = std::make_shared<const Schema<U>>(sub);
    Field f = Base(key, need, "list", "", "", doc);
    f.read = [m, shared](const YamlNode& n, T* t) {
      if (n.IsNull()) return;  // "obstacles:" with nothing under it: none
      for (const YamlNode& e : n.Elements()) FieldOf(m, *t).push_back(shared->Read(e));
    };
    f.check = [m, shared](const T& t, std::string* at) {
      return ListError(FieldOf(m, t), *shared, at);
    };
    f.document = [shared](const std::string& k, std::vector<FieldDoc>* rows) {
      shared->Document(k + "[].", rows);
    };
    return Add(std::move(f));
  }

  // A map read by `sub` into a fresh U, then handed to `store` (for a value that is not a plain
  // member: an optional, or one that a later step derives from).
  template <class U>
  Schema& Nested(const char* key, const Schema<U>& sub, std::function<void(U, T*)> store,
                 const char* doc, Need need = Need::kOptional) {
    auto shared = std::make_shared<const Schema<U>>(sub);
    Field f = Base(key, need, "section", "", "", doc);
    f.read = [shared, store](const YamlNode& n, T* t) { store(shared->Read(n), t); };
    f.document = [shared](const std::string& k, std::vector<FieldDoc>* rows) {
      shared->Document(k + ".", rows);
    };
    return Add(std::move(f));
  }

  // Any other value, read by `read`; `range` and `fallback` document it.
  Schema& Custom(const char* key, Reader read, const char* type, const std::string& range,
                 const std::string& fallback, const char* doc, Need need = Need::kOptional) {
    Field f = Base(key, need, type, range, fallback, doc);
    f.read = std::move(read);
    return Add(std::move(f));
  }

  // Reads the map `n` into `out`: refuses unknown and repeated keys, reads every key given,
  // leaves the others at their value in `out`; a missing required key throws.
  void ReadInto(const YamlNode& n, T* out) const {
    n.ExpectKeys(keys_);
    for (const Field& f : fields_) {
      if (n.Has(f.key)) {
        f.read(n.Child(f.key), out);
      } else if (f.need == Need::kRequired) {
        n.Child(f.key);  // throws: missing required key
      }
    }
  }
  T Read(const YamlNode& n) const {
    T t{};
    ReadInto(n, &t);
    return t;
  }

  // The bounds of every number again, for a T made in code: "" or "key: what" of the first
  // field out of its bound ("agent.control_rate_hz: expected 10..1000 Hz, got 0").
  std::string CheckBounds(const T& t) const {
    std::string key;
    const std::string error = FirstError(t, &key);
    return error.empty() ? "" : key + ": " + error;
  }
  std::string FirstError(const T& t, std::string* key) const {
    for (const Field& f : fields_) {
      std::string below;
      const std::string error = f.check ? f.check(t, &below) : "";
      if (!error.empty()) {
        *key = f.key + below;
        return error;
      }
    }
    return "";
  }

  // The documentation rows of every field, keys prefixed with `prefix` ("planner.").
  void Document(const std::string& prefix, std::vector<FieldDoc>* rows) const {
    for (const Field& f : fields_) {
      rows->push_back({prefix + f.key, f.type, f.range, f.fallback, f.doc});
      if (f.document) f.document(prefix + f.key, rows);
    }
  }
  std::vector<FieldDoc> Document() const {
    std::vector<FieldDoc> rows;
    Document("", &rows);
    return rows;
  }

 private:
  struct Field {
    std::string key;
    Need need = Need::kOptional;
    std::string type, range, fallback, doc;
    Reader read;
    Checker check;
    Documenter document;
  };

  static Field Base(const char* key, Need need, const char* type, const std::string& range,
                    const std::string& fallback, const char* doc) {
    Field f;
    f.key = key;
    f.need = need;
    f.type = type;
    f.range = range;
    f.fallback = need == Need::kRequired ? "required" : fallback;
    f.doc = doc;
    return f;
  }
  Schema& Add(Field f) {
    keys_.push_back(f.key);
    fields_.push_back(std::move(f));
    return *this;
  }
  template <class U>
  static std::string ListError(const std::vector<U>& list, const Schema<U>& sub, std::string* at) {
    for (size_t i = 0; i < list.size(); ++i) {
      std::string below;
      const std::string error = sub.FirstError(list[i], &below);
      if (!error.empty()) {
        *at = "[" + std::to_string(i) + "]." + below;
        return error;
      }
    }
    return "";
  }

  std::vector<std::string> keys_;
  std::vector<Field> fields_;
};

// A reader for a text member that `check` accepts: `check` returns "" for a good value, else
// what was expected ("an IPv4 address (a.b.c.d)"), which the error names with the value.
template <class T>
typename Schema<T>::Reader CheckedText(std::string T::*m, std::string (*check)(const std::string&)) {
  return [m, check](const YamlNode& n, T* t) {
    const std::string what = check(n.AsString());
    if (!what.empty()) n.Fail("expected " + what + ", got " + n.Describe());
    t->*m = n.AsString();
  };
}

}  // namespace haul
