#pragma once
// Typed publishers and subscribers for haul's messages over haul::dds.
//
//   haul::dds::Participant participant(options);
//   haul::msg::Publisher<haul::msg::RobotStatus> status(participant, {RobotStatusTopic(3)});
//   status.Publish(s);
//
// Each message type has a QoS profile (robot_command_writer, ...) and, for MocapFrame and
// PlanStatus, a default topic; the options below can override both. RobotCommand and
// RobotStatus have one topic per robot (RobotCommandTopic(id), RobotStatusTopic(id)), which
// must be given: a Publisher or Subscriber of them without a topic throws dds::DdsError. The
// planner's side of those, one writer or reader per robot of the team, is TeamCommandPublisher
// and TeamStatusSubscriber below. The ROS 2 messages of haul/idl/ros2_messages.h
// (ros2::Twist, ros2::PoseStamped, ros2::Odometry) are served too; they have no default topic
// either ("rt/tb3_1/cmd_vel" must be given), and their default profiles are ros2_command_*
// (Twist) and ros2_sensor_* (PoseStamped, Odometry).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "haul/common/dds.h"
#include "haul/idl/messages.h"

namespace haul::msg {

struct TopicOptions {
  TopicOptions() = default;
  // From a topic name alone: Publisher<RobotStatus> status(participant, RobotStatusTopic(3)).
  TopicOptions(std::string topic_name, std::string profile = "")  // NOLINT: implicit on purpose
      : topic(std::move(topic_name)), qos_profile(std::move(profile)) {}

  std::string topic;        // empty: the message's default topic
  std::string qos_profile;  // empty: "<message>_writer" or "<message>_reader"
};

template <class Message>
class Publisher {
 public:
  explicit Publisher(dds::Participant& participant, const TopicOptions& options = {});
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Thread-safe. False when DDS refused the sample.
  bool Publish(const Message& message);
  int MatchedReaders() const;
  bool AssertLiveliness();
  std::string QosSummary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

template <class Message>
class Subscriber {
 public:
  using OnMessage = std::function<void(const Message&)>;
  // `on_message` runs on a Fast DDS thread for every sample (see haul/common/dds.h).
  Subscriber(dds::Participant& participant, OnMessage on_message, const TopicOptions& options = {},
             const dds::ReaderEvents& events = {});
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  int MatchedWriters() const;
  std::string QosSummary() const;

 private:
  std::unique_ptr<dds::RawReader> reader_;
};

// One RobotCommand writer per robot of the team, on RobotCommandTopic(id); a command goes to
// the writer of its robot_id.
class TeamCommandPublisher {
 public:
  TeamCommandPublisher(dds::Participant& participant, const std::vector<uint32_t>& robot_ids);
  // Thread-safe. False when the robot is not in the team or DDS refused the sample.
  bool Publish(const RobotCommand& command);
  int MatchedReaders(uint32_t robot_id) const;  // 0 for a robot not in the team
  std::string QosSummary() const;               // the writers', all from one profile

 private:
  std::map<uint32_t, std::unique_ptr<Publisher<RobotCommand>>> writers_;
};

struct TeamStatusEvents {
  // Robot `robot_id`'s status writers alive / not alive after a liveliness change.
  std::function<void(uint32_t robot_id, int alive_writers, int not_alive_writers)>
      on_liveliness_changed;
};

// One RobotStatus reader per robot of the team, on RobotStatusTopic(id), all into one callback.
// A status whose robot_id is not its topic's robot (a robot speaking for another) is dropped
// and counted, never passed on.
class TeamStatusSubscriber {
 public:
  TeamStatusSubscriber(dds::Participant& participant, const std::vector<uint32_t>& robot_ids,
                       Subscriber<RobotStatus>::OnMessage on_message,
                       const TeamStatusEvents& events = {});
  ~TeamStatusSubscriber();
  TeamStatusSubscriber(const TeamStatusSubscriber&) = delete;
  TeamStatusSubscriber& operator=(const TeamStatusSubscriber&) = delete;

  int MatchedWriters(uint32_t robot_id) const;  // 0 for a robot not in the team
  std::string QosSummary() const;
  uint64_t MisaddressedSamples() const;  // dropped: robot_id differs from the topic's robot

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haul::msg
