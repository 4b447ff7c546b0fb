#pragma once
// The typed Publisher/Subscriber templates of haul/idl/topics.h, written once for every message.
// Each .cc that instantiates them for its messages first specialises internal::Traits<Message>:
//   using Wire, PubSub;                 the fastddsgen type and its PubSubType
//   static constexpr const char* kTopic, kName, kProfile;   default topic (nullptr: a name is
//                                       required), the message's name for errors, and the
//                                       profile stem ("robot_command" -> robot_command_writer)
//   static constexpr bool kPerRobot;    one topic per robot (RobotCommandTopic(id), ...)
//   static void ToWire(const Message&, Wire&);  static Message FromWire(const Wire&);
// Internal to haul_idl.

#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "haul/idl/topics.h"

namespace haul::msg {
namespace internal {

template <class Message>
struct Traits;

template <class Message>
std::string TopicName(const TopicOptions& o) {
  using T = Traits<Message>;
  if (!o.topic.empty()) return o.topic;
  if (T::kPerRobot) {
    throw dds::DdsError(std::string(T::kName) +
                        " has one topic per robot: give its topic (haul::msg::" + T::kName +
                        "Topic(robot_id)) in TopicOptions");
  }
  if (T::kTopic == nullptr) {
    throw dds::DdsError(std::string("a ROS 2 topic needs a name (TopicOptions::topic, e.g. "
                                    "rt/<namespace>/cmd_vel): ") +
                        T::kName);
  }
  return T::kTopic;
}

template <class Message>
std::string ProfileName(const TopicOptions& o, const char* suffix) {
  return o.qos_profile.empty() ? std::string(Traits<Message>::kProfile) + suffix : o.qos_profile;
}

}  // namespace internal

template <class Message>
struct Publisher<Message>::Impl {
  std::mutex mutex;
  typename internal::Traits<Message>::Wire sample;
  std::unique_ptr<dds::RawWriter> writer;
};

template <class Message>
Publisher<Message>::Publisher(dds::Participant& participant, const TopicOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->writer = std::make_unique<dds::RawWriter>(
      participant,
      dds::WriterOptions{internal::TopicName<Message>(options),
                         internal::ProfileName<Message>(options, "_writer")},
      std::make_unique<typename internal::Traits<Message>::PubSub>());
}

template <class Message>
Publisher<Message>::~Publisher() = default;

template <class Message>
bool Publisher<Message>::Publish(const Message& message) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  internal::Traits<Message>::ToWire(message, impl_->sample);
  return impl_->writer->Write(&impl_->sample);
}

template <class Message>
int Publisher<Message>::MatchedReaders() const {
  return impl_->writer->MatchedReaders();
}

template <class Message>
bool Publisher<Message>::AssertLiveliness() {
  return impl_->writer->AssertLiveliness();
}

template <class Message>
std::string Publisher<Message>::QosSummary() const {
  return impl_->writer->QosSummary();
}

template <class Message>
Subscriber<Message>::Subscriber(dds::Participant& participant, OnMessage on_message,
                                const TopicOptions& options, const dds::ReaderEvents& events) {
  using Wire = typename internal::Traits<Message>::Wire;
  reader_ = std::make_unique<dds::RawReader>(
      participant,
      dds::ReaderOptions{internal::TopicName<Message>(options),
                         internal::ProfileName<Message>(options, "_reader"), events},
      std::make_unique<typename internal::Traits<Message>::PubSub>(),
      [on_message = std::move(on_message)](const void* sample) {
        on_message(internal::Traits<Message>::FromWire(*static_cast<const Wire*>(sample)));
      });
}

template <class Message>
Subscriber<Message>::~Subscriber() = default;

template <class Message>
int Subscriber<Message>::MatchedWriters() const {
  return reader_->MatchedWriters();
}

template <class Message>
std::string Subscriber<Message>::QosSummary() const {
  return reader_->QosSummary();
}

}  // namespace haul::msg
