#include "haul/idl/cyclone_ros2.h"

#include <cstring>

#include "dds/dds.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "geometry_msgs/msg/Twist.h"
#include "nav_msgs/msg/Odometry.h"

namespace haul::cyclone {
namespace {

namespace r2 = haul::msg::ros2;

// ROS 2's DDS type name for idlc's "<pkg>::msg::<Name>": "<pkg>::msg::dds_::<Name>_".
std::string Ros2TypeName(const std::string& idl_name) {
  const size_t at = idl_name.rfind("::");
  return idl_name.substr(0, at) + "::dds_::" + idl_name.substr(at + 2) + "_";
}

// A copy of idlc's descriptor under ROS 2's type name. Cyclone keeps pointers into the
// descriptor for the topic's life, so the copy (and its name) live as long as the process.
const dds_topic_descriptor_t* Ros2Descriptor(const dds_topic_descriptor_t& idl) {
  const char* name = (new std::string(Ros2TypeName(idl.m_typename)))->c_str();
  return new dds_topic_descriptor_t{
      idl.m_size, idl.m_align,          idl.m_flagset,    idl.m_nkeys,
      name,       idl.m_keys,           idl.m_nops,       idl.m_ops,
      idl.m_meta, idl.type_information, idl.type_mapping, idl.restrict_data_representation};
}

[[noreturn]] void Fail(const std::string& what, const std::string& topic, dds_return_t rc) {
  throw CycloneError("Cyclone DDS: " + what + " for topic '" + topic + "': " + dds_strretcode(rc));
}

dds_qos_t* MakeQos(Ros2Qos qos) {
  dds_qos_t* q = dds_create_qos();
  if (qos == Ros2Qos::kDefault) {
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
  }
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

// Cyclone's generated C types: strings are char*, set to the message's own buffers for a write.
r2::Header FromC(const std_msgs_msg_Header& h) {
  return {{h.stamp.sec, h.stamp.nanosec}, h.frame_id != nullptr ? h.frame_id : ""};
}
void ToC(const r2::Header& h, std_msgs_msg_Header* out) {
  out->stamp.sec = h.stamp.sec;
  out->stamp.nanosec = h.stamp.nanosec;
  out->frame_id = const_cast<char*>(h.frame_id.c_str());
}
r2::Vector3 FromC(const geometry_msgs_msg_Vector3& v) { return {v.x, v.y, v.z}; }
void ToC(const r2::Vector3& v, geometry_msgs_msg_Vector3* out) { *out = {v.x, v.y, v.z}; }
r2::Pose FromC(const geometry_msgs_msg_Pose& p) {
  return {{p.position.x, p.position.y, p.position.z},
          {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w}};
}
void ToC(const r2::Pose& p, geometry_msgs_msg_Pose* out) {
  out->position = {p.position.x, p.position.y, p.position.z};
  out->orientation = {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w};
}
r2::Twist FromC(const geometry_msgs_msg_Twist& t) { return {FromC(t.linear), FromC(t.angular)}; }
void ToC(const r2::Twist& t, geometry_msgs_msg_Twist* out) {
  ToC(t.linear, &out->linear);
  ToC(t.angular, &out->angular);
}

template <class Message>
struct CType;

template <>
struct CType<r2::Twist> {
  using C = geometry_msgs_msg_Twist;
  static const dds_topic_descriptor_t* Descriptor(TypeNaming naming) {
    static const dds_topic_descriptor_t* d = Ros2Descriptor(geometry_msgs_msg_Twist_desc);
    return naming == TypeNaming::kRos2 ? d : &geometry_msgs_msg_Twist_desc;
  }
  static r2::Twist From(const C& c) { return FromC(c); }
  static void To(const r2::Twist& m, C* c) { ToC(m, c); }
};

template <>
struct CType<r2::PoseStamped> {
  using C = geometry_msgs_msg_PoseStamped;
  static const dds_topic_descriptor_t* Descriptor(TypeNaming naming) {
    static const dds_topic_descriptor_t* d = Ros2Descriptor(geometry_msgs_msg_PoseStamped_desc);
    return naming == TypeNaming::kRos2 ? d : &geometry_msgs_msg_PoseStamped_desc;
  }
  static r2::PoseStamped From(const C& c) { return {FromC(c.header), FromC(c.pose)}; }
  static void To(const r2::PoseStamped& m, C* c) {
    ToC(m.header, &c->header);
    ToC(m.pose, &c->pose);
  }
};

template <>
struct CType<r2::Odometry> {
  using C = nav_msgs_msg_Odometry;
  static const dds_topic_descriptor_t* Descriptor(TypeNaming naming) {
    static const dds_topic_descriptor_t* d = Ros2Descriptor(nav_msgs_msg_Odometry_desc);
    return naming == TypeNaming::kRos2 ? d : &nav_msgs_msg_Odometry_desc;
  }
  static r2::Odometry From(const C& c) {
    r2::Odometry m;
    m.header = FromC(c.header);
    m.child_frame_id = c.child_frame_id != nullptr ? c.child_frame_id : "";
    m.pose.pose = FromC(c.pose.pose);
    std::memcpy(m.pose.covariance.data(), c.pose.covariance, sizeof(c.pose.covariance));
    m.twist.twist = FromC(c.twist.twist);
    std::memcpy(m.twist.covariance.data(), c.twist.covariance, sizeof(c.twist.covariance));
    return m;
  }
  static void To(const r2::Odometry& m, C* c) {
    ToC(m.header, &c->header);
    c->child_frame_id = const_cast<char*>(m.child_frame_id.c_str());
    ToC(m.pose.pose, &c->pose.pose);
    std::memcpy(c->pose.covariance, m.pose.covariance.data(), sizeof(c->pose.covariance));
    ToC(m.twist.twist, &c->twist.twist);
    std::memcpy(c->twist.covariance, m.twist.covariance.data(), sizeof(c->twist.covariance));
  }
};

template <class Message>
dds_entity_t MakeTopic(const Participant& participant, const std::string& topic,
                       TypeNaming naming) {
  const dds_entity_t t = dds_create_topic(participant.handle(), CType<Message>::Descriptor(naming),
                                          topic.c_str(), nullptr, nullptr);
  if (t < 0) Fail("create topic", topic, t);
  return t;
}

}  // namespace

const char* ToString(Ros2Qos qos) {
  return qos == Ros2Qos::kDefault ? "reliable, keep_last 10, volatile"
                                  : "best_effort, keep_last 5, volatile";
}

Participant::Participant(uint32_t domain_id)
    : handle_(dds_create_participant(domain_id, nullptr, nullptr)) {
  if (handle_ < 0) {
    throw CycloneError("Cyclone DDS: create participant on domain " + std::to_string(domain_id) +
                       ": " + dds_strretcode(handle_));
  }
}

Participant::~Participant() { dds_delete(handle_); }

template <class Message>
Writer<Message>::Writer(Participant& participant, const std::string& topic, Ros2Qos qos,
                        TypeNaming naming)
    : topic_(MakeTopic<Message>(participant, topic, naming)) {
  dds_qos_t* q = MakeQos(qos);
  writer_ = dds_create_writer(participant.handle(), topic_, q, nullptr);
  dds_delete_qos(q);
  if (writer_ < 0) Fail("create writer", topic, writer_);
}

template <class Message>
Writer<Message>::~Writer() {
  dds_delete(writer_);
  dds_delete(topic_);
}

template <class Message>
bool Writer<Message>::Write(const Message& message) {
  typename CType<Message>::C sample{};
  CType<Message>::To(message, &sample);
  return dds_write(writer_, &sample) == DDS_RETCODE_OK;
}

template <class Message>
int Writer<Message>::MatchedReaders() const {
  dds_publication_matched_status_t s{};
  if (dds_get_publication_matched_status(writer_, &s) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(s.current_count);
}

template <class Message>
Reader<Message>::Reader(Participant& participant, const std::string& topic, Ros2Qos qos,
                        TypeNaming naming)
    : topic_(MakeTopic<Message>(participant, topic, naming)) {
  dds_qos_t* q = MakeQos(qos);
  reader_ = dds_create_reader(participant.handle(), topic_, q, nullptr);
  dds_delete_qos(q);
  if (reader_ < 0) Fail("create reader", topic, reader_);
  waitset_ = dds_create_waitset(participant.handle());
  if (waitset_ < 0) Fail("create waitset", topic, waitset_);
  const dds_entity_t unread = dds_create_readcondition(reader_, DDS_NOT_READ_SAMPLE_STATE);
  if (unread < 0) Fail("create read condition", topic, unread);
  const dds_return_t rc = dds_waitset_attach(waitset_, unread, 0);
  if (rc != DDS_RETCODE_OK) Fail("attach read condition", topic, rc);
}

template <class Message>
Reader<Message>::~Reader() {
  dds_delete(waitset_);
  dds_delete(reader_);  // and its read condition
  dds_delete(topic_);
}

template <class Message>
bool Reader<Message>::WaitForData(int64_t timeout_ns) {
  return dds_waitset_wait(waitset_, nullptr, 0, timeout_ns > 0 ? timeout_ns : 0) > 0;
}

template <class Message>
std::vector<Message> Reader<Message>::TakeAll() {
  constexpr size_t kBatch = 16;
  std::vector<Message> out;
  for (;;) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader_, samples, infos, kBatch, kBatch);  // loaned
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      out.push_back(
          CType<Message>::From(*static_cast<const typename CType<Message>::C*>(samples[i])));
    }
    dds_return_loan(reader_, samples, n);
    if (static_cast<size_t>(n) < kBatch) break;
  }
  return out;
}

template <class Message>
int Reader<Message>::MatchedWriters() const {
  dds_subscription_matched_status_t s{};
  if (dds_get_subscription_matched_status(reader_, &s) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(s.current_count);
}

template class Writer<r2::Twist>;
template class Writer<r2::PoseStamped>;
template class Writer<r2::Odometry>;
template class Reader<r2::Twist>;
template class Reader<r2::PoseStamped>;
template class Reader<r2::Odometry>;

}  // namespace haul::cyclone
