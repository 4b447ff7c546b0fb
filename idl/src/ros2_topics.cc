// Publisher/Subscriber for the ROS 2 messages of haul/idl/ros2_messages.h, over the types
// fastddsgen generates from idl/ros2/ with -typeros2 (DDS type names "<pkg>::msg::dds_::<Name>_").
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/Twist.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "haul/idl/ros2_messages.h"
#include "haul/idl/topics.h"
#include "nav_msgs/msg/Odometry.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "topics_impl.h"

namespace haul::msg {
namespace internal {
namespace {

namespace gm = geometry_msgs::msg;

std_msgs::msg::Header ToWire(const ros2::Header& h) {
  builtin_interfaces::msg::Time t;
  t.sec(h.stamp.sec);
  t.nanosec(h.stamp.nanosec);
  std_msgs::msg::Header out;
  out.stamp(t);
  out.frame_id(h.frame_id);
  return out;
}

ros2::Header FromWire(const std_msgs::msg::Header& h) {
  return {{h.stamp().sec(), h.stamp().nanosec()}, h.frame_id()};
}

gm::Vector3 ToWire(const ros2::Vector3& v) {
  gm::Vector3 out;
  out.x(v.x), out.y(v.y), out.z(v.z);
  return out;
}

ros2::Vector3 FromWire(const gm::Vector3& v) { return {v.x(), v.y(), v.z()}; }

gm::Twist ToWire(const ros2::Twist& t) {
  gm::Twist out;
  out.linear(ToWire(t.linear));
  out.angular(ToWire(t.angular));
  return out;
}

ros2::Twist FromWire(const gm::Twist& t) { return {FromWire(t.linear()), FromWire(t.angular())}; }

gm::Pose ToWire(const ros2::Pose& p) {
  gm::Point position;
  position.x(p.position.x), position.y(p.position.y), position.z(p.position.z);
  gm::Quaternion q;
  q.x(p.orientation.x), q.y(p.orientation.y), q.z(p.orientation.z), q.w(p.orientation.w);
  gm::Pose out;
  out.position(position);
  out.orientation(q);
  return out;
}

ros2::Pose FromWire(const gm::Pose& p) {
  const gm::Point& x = p.position();
  const gm::Quaternion& q = p.orientation();
  return {{x.x(), x.y(), x.z()}, {q.x(), q.y(), q.z(), q.w()}};
}

}  // namespace

template <>
struct Traits<ros2::Twist> {
  using Wire = gm::Twist;
  using PubSub = gm::TwistPubSubType;
  static constexpr const char* kTopic = nullptr;  // per robot: rt/<namespace>/cmd_vel
  static constexpr bool kPerRobot = false;
  static constexpr const char* kName = "geometry_msgs/msg/Twist";
  static constexpr const char* kProfile = "ros2_command";
  static void ToWire(const ros2::Twist& m, Wire& out) { out = internal::ToWire(m); }
  static ros2::Twist FromWire(const Wire& in) { return internal::FromWire(in); }
};

template <>
struct Traits<ros2::PoseStamped> {
  using Wire = gm::PoseStamped;
  using PubSub = gm::PoseStampedPubSubType;
  static constexpr const char* kTopic = nullptr;  // per body: rt/<namespace>/<body>/pose
  static constexpr bool kPerRobot = false;
  static constexpr const char* kName = "geometry_msgs/msg/PoseStamped";
  static constexpr const char* kProfile = "ros2_sensor";
  static void ToWire(const ros2::PoseStamped& m, Wire& out) {
    out.header(internal::ToWire(m.header));
    out.pose(internal::ToWire(m.pose));
  }
  static ros2::PoseStamped FromWire(const Wire& in) {
    return {internal::FromWire(in.header()), internal::FromWire(in.pose())};
  }
};

template <>
struct Traits<ros2::Odometry> {
  using Wire = nav_msgs::msg::Odometry;
  using PubSub = nav_msgs::msg::OdometryPubSubType;
  static constexpr const char* kTopic = nullptr;  // per robot: rt/<namespace>/odom
  static constexpr bool kPerRobot = false;
  static constexpr const char* kName = "nav_msgs/msg/Odometry";
  static constexpr const char* kProfile = "ros2_sensor";
  static void ToWire(const ros2::Odometry& m, Wire& out) {
    out.header(internal::ToWire(m.header));
    out.child_frame_id(m.child_frame_id);
    gm::PoseWithCovariance pose;
    pose.pose(internal::ToWire(m.pose.pose));
    pose.covariance(m.pose.covariance);
    out.pose(pose);
    gm::TwistWithCovariance twist;
    twist.twist(internal::ToWire(m.twist.twist));
    twist.covariance(m.twist.covariance);
    out.twist(twist);
  }
  static ros2::Odometry FromWire(const Wire& in) {
    ros2::Odometry m;
    m.header = internal::FromWire(in.header());
    m.child_frame_id = in.child_frame_id();
    m.pose.pose = internal::FromWire(in.pose().pose());
    m.pose.covariance = in.pose().covariance();
    m.twist.twist = internal::FromWire(in.twist().twist());
    m.twist.covariance = in.twist().covariance();
    return m;
  }
};

}  // namespace internal

template class Publisher<ros2::Twist>;
template class Publisher<ros2::PoseStamped>;
template class Publisher<ros2::Odometry>;
template class Subscriber<ros2::Twist>;
template class Subscriber<ros2::PoseStamped>;
template class Subscriber<ros2::Odometry>;

}  // namespace haul::msg
