#include "haul/idl/ros2_messages.h"

#include <cmath>
#include <cstdio>

namespace haul::msg::ros2 {
namespace {

constexpr int64_t kNsPerS = 1000000000;

std::string Fixed(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", v);
  return text;
}

std::string CheckVector(const char* what, double x, double y, double z, double limit) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    return std::string(what) + " is not finite";
  }
  if (std::abs(x) > limit || std::abs(y) > limit || std::abs(z) > limit) {
    return std::string(what) + " (" + Fixed(x) + ", " + Fixed(y) + ", " + Fixed(z) +
           ") is out of range (limit " + Fixed(limit) + ")";
  }
  return "";
}

std::string CheckPose(const char* what, const Pose& p) {
  const std::string where = std::string(what) + ".position";
  std::string problem =
      CheckVector(where.c_str(), p.position.x, p.position.y, p.position.z, kMaxAbsPositionM);
  if (!problem.empty()) return problem;
  const Quaternion& q = p.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(norm)) return std::string(what) + ".orientation is not finite";
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    return std::string(what) + ".orientation is not a unit quaternion (norm " + Fixed(norm) + ")";
  }
  return "";
}

std::string CheckTwistOf(const char* what, const Twist& t) {
  const std::string linear = std::string(what) + ".linear";
  const std::string angular = std::string(what) + ".angular";
  std::string problem =
      CheckVector(linear.c_str(), t.linear.x, t.linear.y, t.linear.z, kMaxAbsSpeed);
  if (problem.empty()) {
    problem = CheckVector(angular.c_str(), t.angular.x, t.angular.y, t.angular.z, kMaxAbsSpeed);
  }
  return problem;
}

std::string CheckStamp(const Time& t) {
  if (t.nanosec >= kNsPerS) return "header.stamp.nanosec " + std::to_string(t.nanosec) + " >= 1e9";
  return "";
}

}  // namespace

std::string TopicName(const std::string& ros_namespace, const std::string& name) {
  return "rt/" + (ros_namespace.empty() ? "" : ros_namespace + "/") + name;
}

Time TimeFromNs(int64_t ns) {
  int64_t sec = ns / kNsPerS;
  int64_t rem = ns % kNsPerS;
  if (rem < 0) {
    rem += kNsPerS;
    --sec;
  }
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(rem)};
}

int64_t NsFromTime(const Time& t) {
  return static_cast<int64_t>(t.sec) * kNsPerS + static_cast<int64_t>(t.nanosec);
}

std::string CheckPoseStamped(const PoseStamped& p) {
  const std::string stamp = CheckStamp(p.header.stamp);
  return stamp.empty() ? CheckPose("pose", p.pose) : stamp;
}

std::string CheckOdometry(const Odometry& o) {
  std::string problem = CheckStamp(o.header.stamp);
  if (problem.empty()) problem = CheckPose("pose.pose", o.pose.pose);
  if (problem.empty()) problem = CheckTwistOf("twist.twist", o.twist.twist);
  return problem;
}

std::string CheckTwist(const Twist& t) { return CheckTwistOf("twist", t); }

}  // namespace haul::msg::ros2
