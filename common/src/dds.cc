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
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/xmlparser/XMLParser.h>
#include <fastrtps/xmlparser/XMLTree.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <shared_mutex>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "handshake_watch.h"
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

// Forwards the participant-level events to haul's callbacks and the handshake watch.
class ParticipantListener final : public fdds::DomainParticipantListener {
 public:
  ParticipantListener(ParticipantEvents events, internal::HandshakeWatch* watch)
      : events_(std::move(events)), watch_(watch) {}

  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    if (info.status == Info::CHANGED_QOS_PARTICIPANT) return;
    const std::string prefix = PrefixText(info.info.m_guid.guidPrefix);
    const std::string name = info.info.m_participantName.to_string();
    const bool alive = info.status == Info::DISCOVERED_PARTICIPANT;
    watch_->OnParticipant(prefix, name, alive);
    if (events_.on_participant) Guard([&] { events_.on_participant(prefix, name, alive); });
  }

  void onParticipantAuthentication(
      fdds::DomainParticipant* participant,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    const std::string prefix = PrefixText(info.guid.guidPrefix);
    const bool authorized = info.status == Info::AUTHORIZED_PARTICIPANT;
    watch_->OnAuthentication(prefix, authorized,
                             std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now().time_since_epoch())
                                 .count());
    if (events_.on_authentication) {
      const std::string local =
          participant != nullptr ? PrefixText(participant->guid().guidPrefix) : "";
      Guard([&] { events_.on_authentication(prefix, authorized, local); });
    }
  }

 private:
  template <class F>
  static void Guard(F&& f) {
    try {
      f();
    } catch (...) {
    }
  }
  ParticipantEvents events_;
  internal::HandshakeWatch* watch_;
};

}  // namespace

// What a participant re-creates when it starts afresh: a writer or a reader of its.
class Endpoint {
 public:
  virtual ~Endpoint() = default;
  virtual void Make() = 0;  // creates the Fast DDS entity; throws DdsError
  virtual void Drop() = 0;  // deletes it
};

class Participant::Impl {
 public:
  explicit Impl(const ParticipantOptions& options)
      : options_(options),
        watch_({options.security.stuck_handshake_s, options.security.watch_prefix}),
        listener_(options.events, &watch_) {
    if (options_.profiles_file.empty()) {
      const char* env = std::getenv("HAUL_DDS_PROFILES");
      if (env != nullptr) options_.profiles_file = env;
    }
    qos_ = LoadQos();
    if (options_.security.enabled) SetUpSecurity();
    CreateParticipant();
    if (options_.security.enabled && options_.security.stuck_handshake_s > 0) {
      watcher_ = std::thread([this] { WatchHandshakes(); });
    }
  }

  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(stop_mutex_);
      stopping_ = true;
    }
    stop_cv_.notify_all();
    if (watcher_.joinable()) watcher_.join();
    DeleteParticipant();
  }

  std::string GuidPrefix() const {
    const std::shared_lock<std::shared_mutex> lock = ShareEntities();
    if (!lock.owns_lock()) return "";  // starting afresh: no prefix yet
    return PrefixText(participant_->guid().guidPrefix);
  }
  uint32_t restarts() const { return restarts_.load(); }

  // Held shared by every use of an entity, exclusively while they are created or re-created.
  std::shared_mutex& entities() { return entities_; }

  // A shared hold on the entities, or none while the participant starts afresh: a caller on
  // Fast DDS's threads must not wait for a re-creation that waits for its callbacks to end;
  // every other wait (an endpoint being created) is brief and waited out, so no sample is lost.
  std::shared_lock<std::shared_mutex> ShareEntities() const {
    for (;;) {
      std::shared_lock<std::shared_mutex> lock(entities_, std::try_to_lock);
      if (lock.owns_lock() || restarting_.load()) return lock;
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  }

  // Registers the type once and creates the topic on first use; the caller holds entities()
  // exclusively. The type support stays for re-creations.
  fdds::TypeSupport TopicFor(const std::string& name, std::unique_ptr<fdds::TopicDataType> type) {
    auto it = topics_.find(name);
    if (it == topics_.end()) {
      it = topics_.emplace(name, TopicEntry{fdds::TypeSupport(type.release()), nullptr}).first;
      CreateTopic(name, &it->second);
    }
    return it->second.support;
  }
  fdds::Topic* topic(const std::string& name) { return topics_.at(name).topic; }
  void Register(Endpoint* e) { endpoints_.push_back(e); }
  void Unregister(Endpoint* e) {
    endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), e), endpoints_.end());
  }

  const std::string& profiles_file() const { return options_.profiles_file; }
  const SecurityOptions& security() const { return options_.security; }
  // Why an entity on `topic` may have been refused: this role's permissions do not cover it.
  std::string PermissionHint(const std::string& topic, bool publish) const {
    const SecurityOptions& sec = options_.security;
    if (!sec.enabled || !sec.check_files) return "";
    const std::vector<std::string>& allowed = publish ? grant_.publish : grant_.subscribe;
    if (GrantCovers(allowed, topic)) return "";
    std::string list;
    for (const std::string& t : allowed) list += (list.empty() ? "" : ", ") + t;
    return "; DDS Security: role '" + sec.role + "' may not " +
           (publish ? "publish" : "subscribe to") + " '" + topic + "' (" + files_.permissions +
           " allows " + (list.empty() ? std::string("none") : list) + ")";
  }
  fdds::Publisher* publisher() { return publisher_; }
  fdds::Subscriber* subscriber() { return subscriber_; }

 private:
  struct TopicEntry {
    fdds::TypeSupport support;
    fdds::Topic* topic;
  };

  fdds::DomainParticipantQos LoadQos() {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
    const std::string& file = options_.profiles_file;
    if (file.empty()) {
      std::cerr << "haul: no DDS profiles file given (set --dds-profiles or HAUL_DDS_PROFILES); "
                   "using Fast DDS defaults\n";
    } else {
      if (!std::ifstream(file)) throw DdsError(file + ": cannot open DDS profiles file");
      if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
        throw DdsError(file + ": Fast DDS rejected this XML profiles file");
      }
      if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) !=
          ReturnCode_t::RETCODE_OK) {
        throw DdsError(file + ": no participant profile '" + options_.participant_profile +
                       "' in this file");
      }
    }
    if (!options_.name.empty()) qos.name(options_.name);
    return qos;
  }

  void SetUpSecurity() {
    const SecurityOptions& sec = options_.security;
    files_ = SecurityFilesFor(sec.dir, sec.role);
    if (sec.check_files) {
      grant_ = CheckSecurityFiles(files_, static_cast<int64_t>(std::time(nullptr)));
      CheckDomain(files_, grant_, options_.domain_id);
    }
    AddSecurityProperties(files_, &qos_);
  }

  // The Fast DDS participant with its publisher, subscriber and the topics made so far.
  void CreateParticipant() {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    participant_ =
        factory->create_participant(options_.domain_id, qos_, &listener_, fdds::StatusMask::none());
    const SecurityOptions& sec = options_.security;
    if (participant_ == nullptr && sec.enabled) {
      throw DdsError("dds: Fast DDS refused a secure participant on domain " +
                     std::to_string(options_.domain_id) + " as role '" + sec.role + "' (files in " +
                     sec.dir + ")" +
                     (sec.check_files ? ", although haul's checks of them passed" : "") +
                     "; Fast DDS's log above may say more");
    }
    if (participant_ == nullptr) {
      throw DdsError("dds: cannot create a participant on domain " +
                     std::to_string(options_.domain_id));
    }
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      throw DdsError("dds: cannot create the publisher or subscriber");
    }
    for (auto& [name, entry] : topics_) CreateTopic(name, &entry);
  }

  void CreateTopic(const std::string& name, TopicEntry* entry) {
    const std::string type_name = entry->support.get_type_name();
    if (participant_->find_type(type_name).empty()) entry->support.register_type(participant_);
    entry->topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (entry->topic == nullptr) throw DdsError("dds: cannot create topic '" + name + "'");
  }

  void DeleteParticipant() {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
    for (auto& [name, entry] : topics_) entry.topic = nullptr;
  }

  // Every 0.25 s: are handshakes stuck (handshake_watch.h)? Then start afresh.
  void WatchHandshakes() {
    std::unique_lock<std::mutex> lock(stop_mutex_);
    while (!stop_cv_.wait_for(lock, std::chrono::milliseconds(250), [this] { return stopping_; })) {
      std::string why;
      if (watch_.Check(qos_.name().to_string(), NowNs(), &why)) Restart(why);
    }
  }

  // A new participant (a new GUID, every handshake again) with every endpoint re-created.
  void Restart(const std::string& why) {
    std::cerr << "haul: DDS Security: " << why << "; participant '" << qos_.name().to_string()
              << "' starts afresh (Fast DDS 2.9.1 leaves some handshakes unfinished; "
                 "deploy/security/README.md)\n";
    restarting_.store(true);
    std::unique_lock<std::shared_mutex> lock(entities_);
    for (Endpoint* e : endpoints_) e->Drop();
    DeleteParticipant();
    watch_.Restarted(NowNs());
    try {
      CreateParticipant();
      for (Endpoint* e : endpoints_) e->Make();
    } catch (const std::exception& e) {
      std::cerr << "haul: DDS Security: starting afresh failed: " << e.what() << "\n";
      std::abort();  // an agent's unit restarts it; no DDS at all would be worse
    }
    restarts_.fetch_add(1);
    restarting_.store(false);
  }

  static int64_t NowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }

  ParticipantOptions options_;
  fdds::DomainParticipantQos qos_;
  SecurityFiles files_;
  Grant grant_;
  internal::HandshakeWatch watch_;
  ParticipantListener listener_;  // outlives participant_
  mutable std::shared_mutex entities_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, TopicEntry> topics_;
  std::vector<Endpoint*> endpoints_;
  std::atomic<uint32_t> restarts_{0};
  std::atomic<bool> restarting_{false};  // Restart() is (about to be) under way
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stopping_ = false;
  std::thread watcher_;
};

Participant::Participant(const ParticipantOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
Participant::~Participant() = default;
const std::string& Participant::profiles_file() const { return impl_->profiles_file(); }
const SecurityOptions& Participant::security() const { return impl_->security(); }
std::string Participant::GuidPrefix() const { return impl_->GuidPrefix(); }
uint32_t Participant::HandshakeRestarts() const { return impl_->restarts(); }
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

class RawWriter::Impl final : public Endpoint {
 public:
  Impl(Participant& participant, const WriterOptions& options,
       std::unique_ptr<fdds::TopicDataType> type)
      : participant_(participant), options_(options) {
    std::unique_lock<std::shared_mutex> lock(participant.impl().entities());
    participant.impl().TopicFor(options.topic, std::move(type));
    Make();
    participant.impl().Register(this);
  }
  ~Impl() override {
    std::unique_lock<std::shared_mutex> lock(participant_.impl().entities());
    participant_.impl().Unregister(this);
    Drop();
  }

  void Make() override {
    Participant::Impl& p = participant_.impl();
    fdds::Topic* topic = p.topic(options_.topic);
    writer_ = participant_.profiles_file().empty()
                  ? p.publisher()->create_datawriter(topic, fdds::DATAWRITER_QOS_DEFAULT)
                  : p.publisher()->create_datawriter_with_profile(topic, options_.qos_profile);
    if (writer_ == nullptr) {
      throw DdsError(ProfileError(participant_, "writer", options_.qos_profile, options_.topic));
    }
  }
  void Drop() override {
    if (writer_ != nullptr) participant_.impl().publisher()->delete_datawriter(writer_);
    writer_ = nullptr;
  }

  // Runs `f(writer)` unless the participant is starting afresh (then `otherwise`): callers may
  // be on Fast DDS's threads, which must not wait for a re-creation that waits for them.
  template <class F, class R>
  R With(F&& f, R otherwise) {
    const std::shared_lock<std::shared_mutex> lock = participant_.impl().ShareEntities();
    if (!lock.owns_lock() || writer_ == nullptr) return otherwise;
    return f(writer_);
  }

 private:
  Participant& participant_;
  const WriterOptions options_;
  fdds::DataWriter* writer_ = nullptr;
};

RawWriter::RawWriter(Participant& participant, const WriterOptions& options,
                     std::unique_ptr<fdds::TopicDataType> type)
    : impl_(std::make_unique<Impl>(participant, options, std::move(type))) {}
RawWriter::~RawWriter() = default;

bool RawWriter::Write(void* sample) {
  return impl_->With([sample](fdds::DataWriter* w) { return w->write(sample); }, false);
}

int RawWriter::MatchedReaders() const {
  return impl_->With(
      [](fdds::DataWriter* w) {
        fdds::PublicationMatchedStatus status;
        w->get_publication_matched_status(status);
        return status.current_count;
      },
      0);
}

std::string RawWriter::QosSummary() const {
  return impl_->With(
      [](fdds::DataWriter* w) {
        const fdds::DataWriterQos qos = w->get_qos();
        return Summarize(qos, qos.history().depth);
      },
      std::string("(starting afresh)"));
}

bool RawWriter::AssertLiveliness() {
  return impl_->With(
      [](fdds::DataWriter* w) { return w->assert_liveliness() == ReturnCode_t::RETCODE_OK; },
      false);
}

class RawReader::Impl final : public fdds::DataReaderListener, public Endpoint {
 public:
  Impl(Participant& participant, const ReaderOptions& options,
       std::unique_ptr<fdds::TopicDataType> type, OnSample on_sample)
      : participant_(participant),
        options_(options),
        events_(options.events),
        on_sample_(std::move(on_sample)) {
    std::unique_lock<std::shared_mutex> lock(participant.impl().entities());
    support_ = participant.impl().TopicFor(options.topic, std::move(type));
    Make();
    participant.impl().Register(this);
  }

  ~Impl() override {
    std::unique_lock<std::shared_mutex> lock(participant_.impl().entities());
    participant_.impl().Unregister(this);
    Drop();
  }

  void Make() override {
    Participant::Impl& p = participant_.impl();
    fdds::Topic* topic = p.topic(options_.topic);
    reader_ =
        participant_.profiles_file().empty()
            ? p.subscriber()->create_datareader(topic, fdds::DATAREADER_QOS_DEFAULT, this)
            : p.subscriber()->create_datareader_with_profile(topic, options_.qos_profile, this);
    if (reader_ == nullptr) {
      throw DdsError(ProfileError(participant_, "reader", options_.qos_profile, options_.topic));
    }
  }
  void Drop() override {
    if (reader_ == nullptr) return;
    reader_->set_listener(nullptr);
    participant_.impl().subscriber()->delete_datareader(reader_);
    reader_ = nullptr;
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

  // As RawWriter::Impl::With.
  template <class F, class R>
  R With(F&& f, R otherwise) const {
    const std::shared_lock<std::shared_mutex> lock = participant_.impl().ShareEntities();
    if (!lock.owns_lock() || reader_ == nullptr) return otherwise;
    return f(reader_);
  }
  int MatchedWriters() const {
    return With(
        [](fdds::DataReader* r) {
          fdds::SubscriptionMatchedStatus status;
          r->get_subscription_matched_status(status);
          return status.current_count;
        },
        0);
  }
  std::string QosSummary() const {
    return With(
        [](fdds::DataReader* r) {
          const fdds::DataReaderQos qos = r->get_qos();
          return Summarize(qos, qos.history().depth);
        },
        std::string("(starting afresh)"));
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
  const ReaderOptions options_;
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

namespace {

namespace xml = eprosima::fastrtps::xmlparser;

// The data_writer (publisher) node named `profile` under `node`, or null.
xml::node_publisher_t* FindWriterProfile(xml::BaseNode* node, const std::string& profile) {
  const xml::NodeType type = node->getType();
  if (type == xml::NodeType::PUBLISHER || type == xml::NodeType::DATA_WRITER) {
    auto* writer = static_cast<xml::node_publisher_t*>(node);
    const auto& attributes = writer->getAttributes();
    const auto name = attributes.find("profile_name");
    return name != attributes.end() && name->second == profile ? writer : nullptr;
  }
  for (const auto& child : node->getChildren()) {
    if (auto* found = FindWriterProfile(child.get(), profile)) return found;
  }
  return nullptr;
}

}  // namespace

std::optional<double> WriterLivelinessLeaseS(const std::string& profiles_file,
                                             const std::string& writer_profile) {
  // Parsed on its own: Fast DDS's profile table keeps the first file's profile of a name for
  // the whole process, and this must read the file it is given.
  if (!std::ifstream(profiles_file)) throw DdsError(profiles_file + ": cannot open DDS profiles file");
  xml::up_base_node_t root;
  if (xml::XMLParser::loadXML(profiles_file, root) != xml::XMLP_ret::XML_OK || !root) {
    throw DdsError(profiles_file + ": Fast DDS rejected this XML profiles file");
  }
  const xml::node_publisher_t* writer = FindWriterProfile(root.get(), writer_profile);
  if (writer == nullptr || writer->get() == nullptr) return std::nullopt;
  const eprosima::fastrtps::Duration_t& lease = writer->get()->qos.m_liveliness.lease_duration;
  if (lease == eprosima::fastrtps::c_TimeInfinite) return std::nullopt;
  return static_cast<double>(lease.seconds) + static_cast<double>(lease.nanosec) * 1e-9;
}

}  // namespace haul::dds
