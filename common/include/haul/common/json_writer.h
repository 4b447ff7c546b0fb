#pragma once
// A tiny streaming JSON writer: objects, arrays, strings, numbers, booleans and null. Every
// JSON haul writes goes through it (reports, the events log's strings, summaries).
// Commas are inserted automatically; non-finite numbers are written as null.

#include <string>
#include <vector>

namespace haul {

class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(const std::string& key);
  JsonWriter& String(const std::string& value);
  JsonWriter& Number(double value);
  JsonWriter& Integer(long long value);
  JsonWriter& Bool(bool value);
  JsonWriter& Null();
  const std::string& str() const { return out_; }

 private:
  void BeforeValue();
  JsonWriter& Open(char bracket);
  JsonWriter& Close(char bracket);
  std::string out_;
  std::vector<bool> first_in_scope_;
  bool after_key_ = false;
};

// "a\"b" for a"b; control characters as \u00XX.
std::string JsonQuote(const std::string& text);

}  // namespace haul
