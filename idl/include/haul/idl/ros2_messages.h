#pragma once
// The ROS 2 messages haul speaks, as plain C++ structs, and how ROS 2 names them on DDS.
//
// They mirror idl/ros2/<package>/msg/<Name>.idl field for field, which are wire-identical to
// ROS 2's own generated IDL: a ROS 2 node (rmw_fastrtps or rmw_cyclonedds) and haul exchange
// them directly, with no ROS 2 installed here. On the wire ROS 2 uses
//   topic      "rt/" + namespace + "/" + name              ("rt/tb3_1/cmd_vel")
//   type name  "<package>::msg::dds_::<Name>_"            ("geometry_msgs::msg::dds_::Twist_")
//   encoding   XCDR1 (plain CDR, little endian), no key
// Publishers and subscribers: haul/idl/topics.h (Publisher<ros2::Twist>, ...; a ROS 2 topic
// always needs TopicOptions::topic). QoS profiles: deploy/dds/haul_profiles.xml (ros2_*).

#include <array>
#include <cstdint>
#include <string>

namespace haul::msg::ros2 {

struct Time {  // builtin_interfaces/msg/Time
  int32_t sec = 0;
  uint32_t nanosec = 0;  // 0..999999999
};

struct Header {  // std_msgs/msg/Header
  Time stamp;
  std::string frame_id;
};

struct Vector3 {  // geometry_msgs/msg/Vector3
  double x = 0.0, y = 0.0, z = 0.0;
};

struct Point {  // geometry_msgs/msg/Point, m
  double x = 0.0, y = 0.0, z = 0.0;
};

struct Quaternion {  // geometry_msgs/msg/Quaternion
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

struct Pose {  // geometry_msgs/msg/Pose
  Point position;
  Quaternion orientation;
};

struct PoseStamped {  // geometry_msgs/msg/PoseStamped
  Header header;
  Pose pose;
};

struct Twist {  // geometry_msgs/msg/Twist: linear m/s, angular rad/s, body frame
  Vector3 linear;
  Vector3 angular;
};

struct PoseWithCovariance {  // geometry_msgs/msg/PoseWithCovariance
  Pose pose;
  std::array<double, 36> covariance{};  // row-major 6x6 (x, y, z, rot x, rot y, rot z)
};

struct TwistWithCovariance {  // geometry_msgs/msg/TwistWithCovariance
  Twist twist;
  std::array<double, 36> covariance{};
};

struct Odometry {  // nav_msgs/msg/Odometry: pose in header.frame_id, twist in child_frame_id
  Header header;
  std::string child_frame_id;
  PoseWithCovariance pose;
  TwistWithCovariance twist;
};

// DDS type names, as ROS 2's middleware layers register them.
inline constexpr const char* kTwistTypeName = "geometry_msgs::msg::dds_::Twist_";
inline constexpr const char* kPoseStampedTypeName = "geometry_msgs::msg::dds_::PoseStamped_";
inline constexpr const char* kOdometryTypeName = "nav_msgs::msg::dds_::Odometry_";

// "rt/<ros_namespace>/<name>", or "rt/<name>" for an empty namespace. `ros_namespace` as the
// team file holds it (no leading '/').
std::string TopicName(const std::string& ros_namespace, const std::string& name);
inline std::string CmdVelTopic(const std::string& ns) { return TopicName(ns, "cmd_vel"); }
inline std::string OdomTopic(const std::string& ns) { return TopicName(ns, "odom"); }
// A mocap driver's pose of one rigid body: rt/<ns>/<body>/pose.
inline std::string PoseTopic(const std::string& ns, const std::string& body) {
  return TopicName(ns, body + "/pose");
}

// Wall-clock ns since the Unix epoch <-> builtin_interfaces/Time.
Time TimeFromNs(int64_t ns);
int64_t NsFromTime(const Time& t);

// Limits of what a received message may hold before haul uses it.
inline constexpr double kMaxAbsPositionM = 1000.0;        // |x|, |y|, |z|: beyond any lab
inline constexpr double kQuaternionNormTolerance = 1e-3;  // | |q| - 1 |
inline constexpr double kMaxAbsSpeed = 100.0;             // m/s and rad/s in a twist

// Each returns an empty string when the message is usable, else what is wrong with it
// ("pose.orientation is not a unit quaternion (norm 0.500)").
std::string CheckPoseStamped(const PoseStamped& pose);
std::string CheckOdometry(const Odometry& odometry);
std::string CheckTwist(const Twist& twist);

}  // namespace haul::msg::ros2
