#pragma once
// From a SourceFrame (mocap system's frame, its names) to the MocapFrame haul publishes:
// the team config's bodies only, converted to haul's world frame W (z up, right-handed).
//
// Frames: Motive streams Y up by default. With up axis y, W = (x, -z, y) of Motive's axes: its
// ground plane X-Z becomes W's x-y plane and the result stays right-handed; the quaternion's
// vector part turns the same way. With up axis z the values pass through.

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "haul/common/team_config.h"
#include "haul/idl/messages.h"
#include "haul/mocap_bridge/source_frame.h"

namespace haul::mocap {

enum class UpAxis { kY, kZ };
const char* ToString(UpAxis axis);                       // "y", "z"
bool FromString(const std::string& text, UpAxis* axis);  // false: not y or z

struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

// A point and an orientation from the mocap frame into W.
void ToWorld(UpAxis up, double x, double y, double z, double* x_W, double* y_W, double* z_W);
Quaternion ToWorld(UpAxis up, const Quaternion& q_mocap);
// Heading in W's x-y plane of the body's x axis: rotation about W's z, in [-pi, pi].
double YawFromQuaternion(const Quaternion& q_W);

struct FrameMapperOptions {
  UpAxis up_axis = UpAxis::kY;
  // One line per warning (a body missing from the config, ...); each is given once only.
  std::function<void(const std::string&)> warn;
};

class FrameMapper {
 public:
  // The bodies to publish, in this order: the payload, then every robot as in `team`.
  FrameMapper(const TeamConfig& team, FrameMapperOptions options);

  // Fills `out` (reusing its storage): one body per configured name. A body the frame tracks
  // gets its pose in W; a body not tracked, with a non-finite pose or a zero quaternion, or
  // absent from the frame, is flagged invalid with a zero pose and an identity quaternion, so
  // that no stale pose is ever published. Bodies the config does not name are ignored, with
  // one warning each. `received_ns`: wall clock at reception; the capture time subtracts the
  // source's latency when it is known.
  void Map(const SourceFrame& frame, int64_t received_ns, msg::MocapFrame* out);

  uint64_t ignored_bodies() const { return ignored_bodies_; }
  uint64_t invalid_bodies() const { return invalid_bodies_; }

 private:
  void WarnOnce(int32_t id, const std::string& name);

  FrameMapperOptions options_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, size_t> index_;
  std::vector<char> seen_;  // per configured body, during Map()
  std::set<std::string> warned_;
  uint64_t ignored_bodies_ = 0;
  uint64_t invalid_bodies_ = 0;
};

}  // namespace haul::mocap
