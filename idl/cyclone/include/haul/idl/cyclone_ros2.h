#pragma once
// ROS 2 topics over Eclipse Cyclone DDS, the other DDS implementation ROS 2 ships with: for the
// programs that play ROS 2 nodes against haul (sim/ haul-ros2-base, the tests in tests/ros2).
// haul's own processes speak Fast DDS; these speak Cyclone, so every exchange between them
// crosses two implementations that share nothing but the wire.
//
//   haul::cyclone::Participant participant(domain_id);       // domain = ROS_DOMAIN_ID
//   haul::cyclone::Reader<haul::msg::ros2::Twist> cmd(participant, "rt/tb3_1/cmd_vel",
//                                                      haul::cyclone::Ros2Qos::kDefault);
//   for (const auto& twist : cmd.TakeAll()) ...
//
// Types: idlc compiles idl/ros2/ (the same files fastddsgen compiles for haul); topics are
// registered under ROS 2's DDS type names ("geometry_msgs::msg::dds_::Twist_", as
// rmw_cyclonedds registers them: idlc itself would name it "geometry_msgs::msg::Twist"), with
// XCDR1 data representation and no XTypes type information, as rmw_cyclonedds does.
// Messages are the plain structs of haul/idl/ros2_messages.h; no Cyclone type appears here.
//
// Threading: one thread per Reader or Writer. Constructors throw CycloneError naming the topic
// and the Cyclone return code; nothing throws after construction.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "haul/idl/ros2_messages.h"

namespace haul::cyclone {

class CycloneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ROS 2's QoS profiles (rmw_qos_profile_*), all volatile with automatic liveliness:
//   kDefault     reliable, keep last 10: rclcpp's create_publisher(topic, 10), `ros2 topic pub`,
//                teleop and base drivers' cmd_vel and odom.
//   kSensorData  best effort, keep last 5: rclcpp::SensorDataQoS, mocap drivers' poses.
enum class Ros2Qos { kDefault, kSensorData };
const char* ToString(Ros2Qos qos);  // "reliable, keep_last 10" / "best_effort, keep_last 5"

// Which DDS type name a topic is registered under: ROS 2's (the only one a ROS 2 node matches),
// or idlc's own "<pkg>::msg::<Name>" (for a test that shows the name is what matters).
enum class TypeNaming { kRos2, kIdlc };

// One DomainParticipant. Must outlive its readers and writers.
class Participant {
 public:
  explicit Participant(uint32_t domain_id);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  int32_t handle() const { return handle_; }

 private:
  int32_t handle_;
};

// Message: msg::ros2::Twist, PoseStamped or Odometry.
template <class Message>
class Writer {
 public:
  Writer(Participant& participant, const std::string& topic, Ros2Qos qos,
         TypeNaming naming = TypeNaming::kRos2);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  bool Write(const Message& message);  // false: Cyclone refused it
  int MatchedReaders() const;

 private:
  int32_t topic_;
  int32_t writer_;
};

template <class Message>
class Reader {
 public:
  Reader(Participant& participant, const std::string& topic, Ros2Qos qos,
         TypeNaming naming = TypeNaming::kRos2);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  // Every valid sample received since the last call, oldest first.
  std::vector<Message> TakeAll();
  // Waits up to `timeout_ns` for a sample to take; true when there is one.
  bool WaitForData(int64_t timeout_ns);
  int MatchedWriters() const;

 private:
  int32_t topic_;
  int32_t reader_;
  int32_t waitset_;
};

}  // namespace haul::cyclone
