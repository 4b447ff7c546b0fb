#include "haul/common/dds.h"

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <climits>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include "haul/common/dds_security.h"

namespace haul::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

std::string Absolute(const std::string& path) {
  char resolved[PATH_MAX];
  return realpath(path.c_str(), resolved) != nullptr ? std::string(resolved) : path;
}

// The properties of Fast DDS's builtin security plugins for `files` (already checked).
void AddSecurityProperties(const SecurityFiles& files, fdds::DomainParticipantQos* qos) {
  const std::pair<const char*, std::string> properties[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + Absolute(files.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + Absolute(files.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", "file://" + Absolute(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca",
       "file://" + Absolute(files.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance",
       "file://" + Absolute(files.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions",
       "file://" + Absolute(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : properties) {
    qos->properties().properties().emplace_back(name, value);
  }
}

std::string PrefixText(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

// Forwards the participant-level events haul asks for; ignores the rest.
class ParticipantListener final : public fdds::DomainParticipantListener {
 public:
  explicit ParticipantListener(ParticipantEvents events) : events_(std::move(events)) {}

  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    if (!events_.on_participant || info.status == Info::CHANGED_QOS_PARTICIPANT) return;
    Guard([&] {
      events_.on_participant(PrefixText(info.info.m_guid.guidPrefix),
                             info.info.m_participantName.to_string(),
                             info.status == Info::DISCOVERED_PARTICIPANT);
    });
  }

  void onParticipantAuthentication(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    if (!events_.on_authentication) return;
    Guard([&] {
      events_.on_authentication(PrefixText(info.guid.guidPrefix),
                                info.status == Info::AUTHORIZED_PARTICIPANT);
    });
  }

  bool wanted() const { return events_.on_participant || events_.on_authentication; }

 private:
  template <class F>
  static void Guard(F&& f) {
    try {
      f();
    } catch (...) {
    }
  }
  ParticipantEvents events_;
};

}  // namespace

class Participant::Impl {
 public:
  explicit Impl(const ParticipantOptions& options) {
    profiles_file_ = options.profiles_file;
    if (profiles_file_.empty()) {
      const char* env = std::getenv("HAUL_DDS_PROFILES");
      if (env != nullptr) profiles_file_ = env;
    }
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
    if (profiles_file_.empty()) {
      std::cerr << "haul: no DDS profiles file given (set --dds-profiles or HAUL_DDS_PROFILES); "
                   "using Fast DDS defaults\n";
    } else {
      LoadProfiles(factory);
      if (factory->get_participant_qos_from_profile(options.participant_profile, qos) !=
          ReturnCode_t::RETCODE_OK) {
        throw DdsError(profiles_file_ + ": no participant profile '" + options.participant_profile +
                       "' in this file");
      }
    }
    if (!options.name.empty()) qos.name(options.name);
    security_ = options.security;
    if (security_.enabled) {
      files_ = SecurityFilesFor(security_.dir, security_.role);
      if (security_.check_files) {
        grant_ = CheckSecurityFiles(files_, static_cast<int64_t>(std::time(nullptr)));
        CheckDomain(files_, grant_, options.domain_id);
      }
      AddSecurityProperties(files_, &qos);
    }
    listener_ = std::make_unique<ParticipantListener>(options.events);
    participant_ = listener_->wanted()
                       ? factory->create_participant(options.domain_id, qos, listener_.get(),
                                                     fdds::StatusMask::none())
                       : factory->create_participant(options.domain_id, qos);
    if (participant_ == nullptr && security_.enabled) {
      throw DdsError("dds: Fast DDS refused a secure participant on domain " +
                     std::to_string(options.domain_id) + " as role '" + security_.role +
                     "' (files in " + security_.dir + ")" +
                     (security_.check_files ? ", although haul's checks of them passed" : "") +
                     "; Fast DDS's log above may say more");
    }
    if (participant_ == nullptr) {
      throw DdsError("dds: cannot create a participant on domain " +
                     std::to_string(options.domain_id));
    }
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      throw DdsError("dds: cannot create the publisher or subscriber");
    }
  }

  ~Impl() {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  std::string GuidPrefix() const { return PrefixText(participant_->guid().guidPrefix); }

  // Registers the type once and returns the topic, creating it on first use.
  fdds::Topic* TopicFor(const std::string& name, std::unique_ptr<fdds::TopicDataType> type) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport support(type.release());
    const std::string type_name = support.get_type_name();
    if (participant_->find_type(type_name).empty()) support.register_type(participant_);
    fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw DdsError("dds: cannot create topic '" + name + "'");
    topics_[name] = topic;
    return topic;
  }

  const std::string& profiles_file() const { return profiles_file_; }
  const SecurityOptions& security() const { return security_; }
  // Why an entity on `topic` may have been refused: this role's permissions do not cover it.
  std::string PermissionHint(const std::string& topic, bool publish) const {
    if (!security_.enabled || !security_.check_files) return "";
    const std::vector<std::string>& allowed = publish ? grant_.publish : grant_.subscribe;
    if (GrantCovers(allowed, topic)) return "";
    std::string list;
    for (const std::string& t : allowed) list += (list.empty() ? "" : ", ") + t;
    return "; DDS Security: role '" + security_.role + "' may not " +
           (publish ? "publish" : "subscribe to") + " '" + topic + "' (" + files_.permissions +
           " allows " + (list.empty() ? std::string("none") : list) + ")";
  }
  fdds::Publisher* publisher() { return publisher_; }
  fdds::Subscriber* subscriber() { return subscriber_; }

 private:
  void LoadProfiles(fdds::DomainParticipantFactory* factory) {
    if (!std::ifstream(profiles_file_)) {
      throw DdsError(profiles_file_ + ": cannot open DDS profiles file");
    }
    if (factory->load_XML_profiles_file(profiles_file_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError(profiles_file_ + ": Fast DDS rejected this XML profiles file");
    }
  }

  std::string profiles_file_;
  SecurityOptions security_;
  SecurityFiles files_;
  Grant grant_;
  std::unique_ptr<ParticipantListener> listener_;  // outlives participant_
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
};

Participant::Participant(const ParticipantOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
Participant::~Participant() = default;
const std::string& Participant::profiles_file() const { return impl_->profiles_file(); }
const SecurityOptions& Participant::security() const { return impl_->security(); }
std::string Participant::GuidPrefix() const { return impl_->GuidPrefix(); }
std::string Participant::SecuritySummary() const {
  const SecurityOptions& s = security();
  return s.enabled ? "DDS Security on, as " + s.role + " (" + s.dir + ")" : "DDS Security off";
}

namespace {

std::string ProfileError(Participant& p, const std::string& kind, const std::string& profile,
                         const std::string& topic) {
  const std::string file = p.profiles_file().empty() ? "dds" : p.profiles_file();
  const std::string hint = p.impl().PermissionHint(topic, kind == "writer");
  if (!hint.empty()) {
    return "dds: cannot create a " + kind + " for topic '" + topic + "'" + hint;
  }
  return file + ": cannot create a " + kind + " for topic '" + topic + "' from profile '" +
         profile + "' (is it defined in that file, and is its QoS consistent?" +
         (p.security().enabled ? " Or did DDS Security refuse it?)" : ")");
}

std::string Seconds(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return "infinite";
  std::ostringstream out;
  out << d.to_ns() * 1e-9 << " s";
  return out.str();
}

template <class Qos>
std::string Summarize(const Qos& qos, int depth) {
  std::ostringstream out;
  out << (qos.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS ? "reliable" : "best_effort")
      << ", keep_last " << depth << ", deadline " << Seconds(qos.deadline().period)
      << ", liveliness ";
  switch (qos.liveliness().kind) {
    case fdds::AUTOMATIC_LIVELINESS_QOS:
      out << "automatic";
      break;
    case fdds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
      out << "manual_by_participant";
      break;
    case fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
      out << "manual_by_topic";
      break;
  }
  out << " lease " << Seconds(qos.liveliness().lease_duration);
  return out.str();
}

}  // namespace

class RawWriter::Impl {
 public:
  Impl(Participant& participant, const WriterOptions& options,
       std::unique_ptr<fdds::TopicDataType> type)
      : participant_(participant) {
    fdds::Topic* topic = participant.impl().TopicFor(options.topic, std::move(type));
    if (participant.profiles_file().empty()) {
      writer_ =
          participant.impl().publisher()->create_datawriter(topic, fdds::DATAWRITER_QOS_DEFAULT);
    } else {
      writer_ = participant.impl().publisher()->create_datawriter_with_profile(topic,
                                                                               options.qos_profile);
    }
    if (writer_ == nullptr) {
      throw DdsError(ProfileError(participant, "writer", options.qos_profile, options.topic));
    }
  }
  ~Impl() { participant_.impl().publisher()->delete_datawriter(writer_); }

  fdds::DataWriter* writer() { return writer_; }

 private:
  Participant& participant_;
  fdds::DataWriter* writer_ = nullptr;
};

RawWriter::RawWriter(Participant& participant, const WriterOptions& options,
                     std::unique_ptr<fdds::TopicDataType> type)
    : impl_(std::make_unique<Impl>(participant, options, std::move(type))) {}
RawWriter::~RawWriter() = default;

bool RawWriter::Write(void* sample) { return impl_->writer()->write(sample); }

int RawWriter::MatchedReaders() const {
  fdds::PublicationMatchedStatus status;
  impl_->writer()->get_publication_matched_status(status);
  return status.current_count;
}

std::string RawWriter::QosSummary() const {
  const fdds::DataWriterQos qos = impl_->writer()->get_qos();
  return Summarize(qos, qos.history().depth);
}

bool RawWriter::AssertLiveliness() {
  return impl_->writer()->assert_liveliness() == ReturnCode_t::RETCODE_OK;
}

class RawReader::Impl : public fdds::DataReaderListener {
 public:
  Impl(Participant& participant, const ReaderOptions& options,
       std::unique_ptr<fdds::TopicDataType> type, OnSample on_sample)
      : participant_(participant), events_(options.events), on_sample_(std::move(on_sample)) {
    fdds::Topic* topic = participant.impl().TopicFor(options.topic, std::move(type));
    support_ =
        participant.impl().subscriber()->get_participant()->find_type(topic->get_type_name());
    if (participant.profiles_file().empty()) {
      reader_ = participant.impl().subscriber()->create_datareader(
          topic, fdds::DATAREADER_QOS_DEFAULT, this);
    } else {
      reader_ = participant.impl().subscriber()->create_datareader_with_profile(
          topic, options.qos_profile, this);
    }
    if (reader_ == nullptr) {
      throw DdsError(ProfileError(participant, "reader", options.qos_profile, options.topic));
    }
  }

  ~Impl() override {
    reader_->set_listener(nullptr);
    participant_.impl().subscriber()->delete_datareader(reader_);
  }

  void on_data_available(fdds::DataReader* reader) override {
    void* sample = support_->createData();
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Guard([&] { on_sample_(sample); });
    }
    support_->deleteData(sample);
  }

  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    if (events_.on_liveliness_changed) {
      Guard([&] { events_.on_liveliness_changed(status.alive_count, status.not_alive_count); });
    }
  }

  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& status) override {
    if (events_.on_deadline_missed) {
      Guard([&] { events_.on_deadline_missed(static_cast<uint32_t>(status.total_count)); });
    }
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    if (events_.on_matched) Guard([&] { events_.on_matched(status.current_count); });
  }

  int MatchedWriters() const {
    fdds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  std::string QosSummary() const {
    const fdds::DataReaderQos qos = reader_->get_qos();
    return Summarize(qos, qos.history().depth);
  }

  uint64_t callback_errors() const { return callback_errors_.load(); }

 private:
  template <class F>
  void Guard(F&& f) {
    try {
      f();
    } catch (...) {
      callback_errors_.fetch_add(1);
    }
  }

  Participant& participant_;
  ReaderEvents events_;
  OnSample on_sample_;
  fdds::TypeSupport support_;
  fdds::DataReader* reader_ = nullptr;
  std::atomic<uint64_t> callback_errors_{0};
};

RawReader::RawReader(Participant& participant, const ReaderOptions& options,
                     std::unique_ptr<fdds::TopicDataType> type, OnSample on_sample)
    : impl_(std::make_unique<Impl>(participant, options, std::move(type), std::move(on_sample))) {}
RawReader::~RawReader() = default;
int RawReader::MatchedWriters() const { return impl_->MatchedWriters(); }
std::string RawReader::QosSummary() const { return impl_->QosSummary(); }
uint64_t RawReader::CallbackErrors() const { return impl_->callback_errors(); }

}  // namespace haul::dds
