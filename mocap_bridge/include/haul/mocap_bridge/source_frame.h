#pragma once
// A motion-capture frame as a source delivers it, before any conversion: positions and
// quaternions exactly as the mocap system sent them (Motive's frame), names from its model
// definitions. Every source (NatNet over UDP, a pcap replay, a CSV replay) produces these.

#include <cstdint>
#include <string>
#include <vector>

namespace haul::mocap {

struct SourceBody {
  int32_t id = 0;
  std::string name;  // empty while the mocap system has not named the id (no MODELDEF yet)
  double x = 0.0, y = 0.0, z = 0.0;  // m, mocap frame
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
  double mean_error_m = 0.0;
  bool tracking_valid = false;
};

struct SourceFrame {
  uint64_t frame_number = 0;
  double timestamp_s = 0.0;  // mocap system's time of the frame
  // Camera mid-exposure to transmission by the server, when the source knows it; else -1.
  int64_t capture_latency_ns = -1;
  // False while the source has no model definitions (a NatNet stream before its first
  // MODELDEF): no body can be named yet, so the bridge does not publish such frames.
  bool names_known = true;
  std::vector<SourceBody> bodies;
};

// The --decode contract, one JSON object on one line (no newline), field names stable:
//   {"frame_number": 7, "timestamp_s": 1.5, "bodies": [{"id": 2, "name": "robot1", "x": 1,
//    "y": 2, "z": 0.5, "qx": 0, "qy": 0.70710677, "qz": 0, "qw": 0.70710677, "error": 0.25,
//    "valid": true}]}
// Numbers are the shortest text that reads back to the same value (as a float when the value
// is one, as NatNet's are); a non-finite number is written as null.
std::string ToJsonLine(const SourceFrame& frame);

}  // namespace haul::mocap
