#pragma once
// Typed publishers and subscribers for haul's messages over haul::dds.
//
//   haul::dds::Participant participant({.profiles_file = "deploy/dds/haul_profiles.xml"});
//   haul::msg::Publisher<haul::msg::RobotCommand> commands(participant);
//   commands.Publish(command);
//
// Each message type has a default topic and QoS profile (robot_command_writer, ...), which the
// options below can override. Available for RobotCommand, RobotStatus, MocapFrame, PlanStatus.

#include <functional>
#include <memory>
#include <string>

#include "haul/common/dds.h"
#include "haul/idl/messages.h"

namespace haul::msg {

struct TopicOptions {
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

}  // namespace haul::msg
