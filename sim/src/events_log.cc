#include "haul/sim/events_log.h"

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "haul/common/yaml_config.h"

namespace haul::sim {
namespace {

bool IsNumber(const std::string& text) {
  static const std::regex kNumber("-?[0-9]+(\\.[0-9]+)?([eE][-+]?[0-9]+)?");
  return std::regex_match(text, kNumber);
}

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char code[8];
      std::snprintf(code, sizeof(code), "\\u%04x", c);
      out += code;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

SimEvent ParseLine(const std::string& line, const std::string& where) {
  const YamlNode n = YamlNode::LoadString(line, where);  // a JSON object is a YAML flow map
  SimEvent e;
  e.t_s = n.Child("t_s").AsNumber();
  e.kind = n.String("kind");
  for (const std::string& key : n.Keys()) {
    if (key == "t_s" || key == "kind") continue;
    const YamlNode v = n.Child(key);
    if (!v.IsScalar()) v.Fail("expected a number or a string, got " + v.Describe());
    e.fields.emplace_back(key, v.Describe());
  }
  return e;
}

}  // namespace

std::string SimEvent::Field(const std::string& key) const {
  for (const auto& [k, v] : fields) {
    if (k == key) return v;
  }
  return "";
}

std::string SimEvent::Text() const {
  std::string text = kind;
  for (const auto& [k, v] : fields) text += k == "type" ? " " + v : " " + k + "=" + v;
  return text;
}

std::string EventJsonLine(const SimEvent& event) {
  char t[32];
  std::snprintf(t, sizeof(t), "%.3f", event.t_s);
  std::string line = std::string("{\"t_s\": ") + t + ", \"kind\": " + JsonString(event.kind);
  for (const auto& [k, v] : event.fields) {
    line += ", " + JsonString(k) + ": " + (IsNumber(v) ? v : JsonString(v));
  }
  return line + "}\n";
}

int64_t ReadEventsLogStart(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line) || in.eof()) return 0;  // no whole first line yet
  const SimEvent e = ParseLine(line, path + ":1");
  if (e.kind != "start") throw std::runtime_error(path + ":1: expected the start line, got " + e.kind);
  return std::stoll(e.Field("wall_ns"));
}

EventsLog ReadEventsLog(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EventsLog log;
  std::string line;
  int number = 0;
  for (std::istringstream lines(text.str()); std::getline(lines, line);) {
    ++number;
    if (lines.eof()) break;  // no newline yet: the writer is still on it
    const SimEvent e = ParseLine(line, path + ":" + std::to_string(number));
    if (e.kind == "start") {
      const std::string wall = e.Field("wall_ns");
      if (wall.empty() || wall.find_first_not_of("0123456789") != std::string::npos) {
        throw std::runtime_error(path + ":" + std::to_string(number) +
                                 ": the start line has no wall_ns, got '" + wall + "'");
      }
      log.start_wall_ns = std::stoll(wall);
      continue;
    }
    log.events.push_back(e);
  }
  return log;
}

}  // namespace haul::sim
