#include "haul/sim/events_log.h"

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "haul/common/json_writer.h"
#include "haul/common/yaml_config.h"

namespace haul::sim {
namespace {

bool IsNumber(const std::string& text) {
  static const std::regex kNumber("-?(0|[1-9][0-9]*)(\\.[0-9]+)?([eE][-+]?[0-9]+)?");  // JSON's
  return std::regex_match(text, kNumber);
}

SimEvent ParseLine(const std::string& line, const std::string& where) {
  const YamlNode n = YamlNode::LoadString(line, where);  // a JSON object is a YAML flow map
  SimEvent e;
  e.t_s = n.Child("t_s").AsNumber();
  e.kind = n.String("kind");
  for (const std::string& key : n.Keys()) {
    if (key == "t_s" || key == "kind") continue;
    e.fields.emplace_back(key, n.Child(key).Scalar());
  }
  return e;
}

// The start line's wall_ns, checked.
int64_t StartWallNs(const SimEvent& start, const std::string& where) {
  const std::string wall = start.Field("wall_ns");
  if (wall.empty() || wall.size() > 19 || wall.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error(where + ": the start line has no wall_ns, got '" + wall + "'");
  }
  return std::stoll(wall);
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
  std::string line = std::string("{\"t_s\": ") + t + ", \"kind\": " + JsonQuote(event.kind);
  for (const auto& [k, v] : event.fields) {
    line += ", " + JsonQuote(k) + ": " + (IsNumber(v) ? v : JsonQuote(v));
  }
  return line + "}\n";
}

int64_t ReadEventsLogStart(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line) || in.eof()) return 0;  // no whole first line yet
  const SimEvent e = ParseLine(line, path + ":1");
  if (e.kind != "start") throw std::runtime_error(path + ":1: expected the start line, got " + e.kind);
  return StartWallNs(e, path + ":1");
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
      log.start_wall_ns = StartWallNs(e, path + ":" + std::to_string(number));
      continue;
    }
    log.events.push_back(e);
  }
  return log;
}

}  // namespace haul::sim
