#include "haul/mocap_bridge/source_frame.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace haul::mocap {
namespace {

void AppendNumber(std::string* out, double v) {
  if (!std::isfinite(v)) {
    out->append("null");
    return;
  }
  char buffer[32];
  const float f = static_cast<float>(v);
  // NatNet sends floats: print the float's shortest form, not its widened double's digits.
  const std::to_chars_result r = static_cast<double>(f) == v
                                     ? std::to_chars(buffer, buffer + sizeof(buffer), f)
                                     : std::to_chars(buffer, buffer + sizeof(buffer), v);
  out->append(buffer, r.ptr);
}

void AppendString(std::string* out, const std::string& s) {
  out->push_back('"');
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
      out->append(escaped);
    } else {
      out->push_back(c);
    }
  }
  out->push_back('"');
}

void AppendField(std::string* out, const char* name, double v) {
  out->append(", \"").append(name).append("\": ");
  AppendNumber(out, v);
}

}  // namespace

std::string ToJsonLine(const SourceFrame& frame) {
  std::string out = "{\"frame_number\": " + std::to_string(frame.frame_number);
  AppendField(&out, "timestamp_s", frame.timestamp_s);
  out.append(", \"bodies\": [");
  for (size_t i = 0; i < frame.bodies.size(); ++i) {
    const SourceBody& b = frame.bodies[i];
    out.append(i == 0 ? "{" : ", {").append("\"id\": ").append(std::to_string(b.id));
    out.append(", \"name\": ");
    AppendString(&out, b.name);
    AppendField(&out, "x", b.x);
    AppendField(&out, "y", b.y);
    AppendField(&out, "z", b.z);
    AppendField(&out, "qx", b.qx);
    AppendField(&out, "qy", b.qy);
    AppendField(&out, "qz", b.qz);
    AppendField(&out, "qw", b.qw);
    AppendField(&out, "error", b.mean_error_m);
    out.append(", \"valid\": ").append(b.tracking_valid ? "true}" : "false}");
  }
  out.append("]}");
  return out;
}

}  // namespace haul::mocap
