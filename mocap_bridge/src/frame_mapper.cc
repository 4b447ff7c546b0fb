#include "haul/mocap_bridge/frame_mapper.h"

#include <cmath>

namespace haul::mocap {
namespace {

struct AxisName {
  UpAxis axis;
  const char* name;
};
constexpr AxisName kAxisNames[] = {{UpAxis::kY, "y"}, {UpAxis::kZ, "z"}};

void SetInvalid(msg::MocapRigidBody* b) {
  b->x_m = b->y_m = b->z_m = 0.0;
  b->qx = b->qy = b->qz = 0.0;
  b->qw = 1.0;
  b->tracking_valid = false;
}

bool SetPose(UpAxis up, const SourceBody& s, msg::MocapRigidBody* b) {
  const double n = std::sqrt(s.qx * s.qx + s.qy * s.qy + s.qz * s.qz + s.qw * s.qw);
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.z) || !std::isfinite(n) ||
      n < 1e-6) {
    return false;
  }
  ToWorld(up, s.x, s.y, s.z, &b->x_m, &b->y_m, &b->z_m);
  const Quaternion q = ToWorld(up, {s.qx / n, s.qy / n, s.qz / n, s.qw / n});
  b->qx = q.x;
  b->qy = q.y;
  b->qz = q.z;
  b->qw = q.w;
  b->tracking_valid = true;
  return true;
}

}  // namespace

const char* ToString(UpAxis axis) {
  for (const AxisName& a : kAxisNames) {
    if (a.axis == axis) return a.name;
  }
  return "invalid";
}

bool FromString(const std::string& text, UpAxis* axis) {
  for (const AxisName& a : kAxisNames) {
    if (text == a.name) {
      *axis = a.axis;
      return true;
    }
  }
  return false;
}

void ToWorld(UpAxis up, double x, double y, double z, double* x_W, double* y_W, double* z_W) {
  if (up == UpAxis::kZ) {
    *x_W = x;
    *y_W = y;
    *z_W = z;
  } else {
    *x_W = x;
    *y_W = -z;
    *z_W = y;
  }
}

Quaternion ToWorld(UpAxis up, const Quaternion& q) {
  Quaternion out = q;
  ToWorld(up, q.x, q.y, q.z, &out.x, &out.y, &out.z);
  return out;
}

double YawFromQuaternion(const Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

FrameMapper::FrameMapper(const TeamConfig& team, FrameMapperOptions options)
    : options_(std::move(options)) {
  names_.push_back(team.payload_mocap_body);
  for (const RobotConfig& r : team.robots) names_.push_back(r.mocap_body);
  for (size_t i = 0; i < names_.size(); ++i) index_[names_[i]] = i;
  seen_.assign(names_.size(), 0);
}

void FrameMapper::WarnOnce(int32_t id, const std::string& name) {
  ++ignored_bodies_;
  const std::string key = name.empty() ? "#" + std::to_string(id) : name;
  if (!warned_.insert(key).second || !options_.warn) return;
  if (name.empty()) {
    options_.warn("rigid body id " + std::to_string(id) +
                  " has no name (no MODELDEF for it yet); ignoring it until it is named");
  } else {
    options_.warn("rigid body '" + name + "' (id " + std::to_string(id) +
                  ") is not in the team config (payload.mocap_body, robots[].mocap_body); "
                  "ignoring it");
  }
}

void FrameMapper::Map(const SourceFrame& frame, int64_t received_ns, msg::MocapFrame* out) {
  out->frame_number = frame.frame_number;
  out->received_time_ns = received_ns;
  out->capture_time_ns =
      frame.capture_latency_ns >= 0 ? received_ns - frame.capture_latency_ns : received_ns;
  out->bodies.resize(names_.size());
  std::fill(seen_.begin(), seen_.end(), 0);
  for (const SourceBody& s : frame.bodies) {
    const auto at = index_.find(s.name);
    if (at == index_.end()) {
      WarnOnce(s.id, s.name);
      continue;
    }
    msg::MocapRigidBody& b = out->bodies[at->second];
    seen_[at->second] = 1;
    b.id = s.id;
    b.mean_marker_error_m = s.mean_error_m;
    if (!s.tracking_valid || !SetPose(options_.up_axis, s, &b)) SetInvalid(&b);
  }
  for (size_t i = 0; i < names_.size(); ++i) {
    msg::MocapRigidBody& b = out->bodies[i];
    b.name = names_[i];
    if (!seen_[i]) {
      b.id = -1;
      b.mean_marker_error_m = 0.0;
      SetInvalid(&b);
    }
    if (!b.tracking_valid) ++invalid_bodies_;
  }
}

}  // namespace haul::mocap
