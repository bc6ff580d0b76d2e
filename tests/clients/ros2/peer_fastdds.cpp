// The ROS 2 robot on eProsima Fast DDS (ROS 2's default middleware), with types fastddsgen generates from
// the same IDL as fa-bridge's: the peer of clients_ros2_fastdds_tests. Discovery: UDPv4 on 127.0.0.1 only
// (no builtin transports, so no shared memory and no other interface), unicast peers on 127.0.0.1, set in
// code: a copy of PARTICIPANT_QOS_DEFAULT would fall back to the builtin transports on every interface.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <functional>
#include <map>

#include "geometry_msgsPubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "ros2_rig.hpp"
#include "rosgraph_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"
#include "tf2_msgsPubSubTypes.h"
#include "visualization_msgsPubSubTypes.h"

namespace fa_ros2_test {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace gm = geometry_msgs::msg::dds_;
namespace vm = visualization_msgs::msg::dds_;

builtin_interfaces::msg::dds_::Time_ msgTime(const Stamp& s) {
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec(s.sec);
  t.nanosec(s.nanosec);
  return t;
}
Stamp stamp(const builtin_interfaces::msg::dds_::Time_& t) { return {t.sec(), t.nanosec()}; }
std_msgs::msg::dds_::Header_ header(const Stamp& s, const std::string& frame) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp(msgTime(s));
  h.frame_id(frame);
  return h;
}
gm::Pose_ msgPose(const Pose3& p) {
  gm::Pose_ m;
  m.position().x(p.x);
  m.position().y(p.y);
  m.position().z(p.z);
  m.orientation().x(p.qx);
  m.orientation().y(p.qy);
  m.orientation().z(p.qz);
  m.orientation().w(p.qw);
  return m;
}
Pose3 pose(const gm::Pose_& p) {
  return {p.position().x(),    p.position().y(),    p.position().z(),   p.orientation().x(),
          p.orientation().y(), p.orientation().z(), p.orientation().w()};
}

struct Qos {
  int depth;
  bool reliable, transient_local;
};

template <class Q>
void apply(Q& q, Qos r) {
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = r.depth;
  q.reliability().kind = r.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      r.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  // Unbounded sequences (maps, marker arrays): buffers grow with the samples, as rmw_fastrtps sets it.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

/// Calls `on_sample` for each valid sample of type T that arrives.
template <class T>
class Listener : public dds::DataReaderListener {
 public:
  explicit Listener(std::function<void(const T&)> on_sample) : on_sample_(std::move(on_sample)) {}
  void on_data_available(dds::DataReader* reader) override {
    T sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample);
    }
  }

 private:
  std::function<void(const T&)> on_sample_;
};

class FastDdsPeer : public Peer {
 public:
  FastDdsPeer(int domain, const PeerTopics& t) {
    dds::DomainParticipantQos pqos;
    pqos.name("fa_ros2_test_peer");
    pqos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    udp->maxInitialPeersRange = 32;
    pqos.transport().user_transports.push_back(udp);
    eprosima::fastrtps::rtps::Locator_t lo;
    lo.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(lo, 127, 0, 0, 1);
    pqos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(lo);
    pqos.wire_protocol().default_unicast_locator_list.push_back(lo);
    pqos.wire_protocol().builtin.initialPeersList.push_back(lo);
    pp_ = dds::DomainParticipantFactory::get_instance()->create_participant(domain, pqos);
    if (!pp_) throw std::runtime_error("Fast DDS: create_participant failed");
    pub_ = pp_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    sub_ = pp_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    // The QoS of tf2_ros's broadcasters, map_server, a tracker, and of subscribers with QoS(10).
    tf_ = writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>(t.tf, {100, true, false});
    tf_static_ = writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>(t.tf_static, {1, true, true});
    person_ = writer<gm::PoseStamped_PubSubType>(t.person, {10, true, false});
    people_ = writer<gm::PoseArray_PubSubType>(t.people, {10, true, false});
    map_ = writer<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(t.map, {1, true, true});
    select_ = writer<std_msgs::msg::dds_::String_PubSubType>(t.select_target, {10, true, false});
    select_point_ = writer<gm::PointStamped_PubSubType>(t.select_point, {10, true, false});
    odom_ = writer<nav_msgs::msg::dds_::Odometry_PubSubType>(t.odom, {10, true, false});
    clock_ = writer<rosgraph_msgs::msg::dds_::Clock_PubSubType>(t.clock, {1, false, false});
    auto goal = [this](std::vector<GoalSeen>& into) {
      return [this, &into](const gm::PoseStamped_& m) {
        std::lock_guard l(mutex_);
        into.push_back(
            {stamp(m.header().stamp()), m.header().frame_id(), pose(m.pose()), stampNow().seconds()});
      };
    };
    reader<gm::PoseStamped_PubSubType, gm::PoseStamped_>(t.goal, {10, true, false}, goal(seen_.goals));
    reader<gm::PoseStamped_PubSubType, gm::PoseStamped_>(t.start_goal, {10, true, false},
                                                         goal(seen_.start_goals));
    reader<std_msgs::msg::dds_::String_PubSubType, std_msgs::msg::dds_::String_>(
        t.state, {1, true, true}, [this](const std_msgs::msg::dds_::String_& m) {
          std::lock_guard l(mutex_);
          seen_.states.push_back(m.data());
        });
    reader<vm::MarkerArray_PubSubType, vm::MarkerArray_>(t.tree, {10, true, false},
                                                         [this](const vm::MarkerArray_& m) {
                                                           auto seen = markers(m);
                                                           std::lock_guard l(mutex_);
                                                           seen_.trees.push_back(std::move(seen));
                                                         });
    reader<vm::MarkerArray_PubSubType, vm::MarkerArray_>(t.people_markers, {10, true, false},
                                                         [this](const vm::MarkerArray_& m) {
                                                           auto seen = markers(m);
                                                           std::lock_guard l(mutex_);
                                                           seen_.people.push_back(std::move(seen));
                                                         });
  }
  ~FastDdsPeer() override {
    pp_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(pp_);
  }
  std::string vendor() const override { return "Fast DDS"; }

  void sendTf(const std::vector<Transform>& t) override { writeTf(tf_, t); }
  void sendTfStatic(const std::vector<Transform>& t) override { writeTf(tf_static_, t); }
  void sendPerson(const Stamp& s, const std::string& frame, const Pose3& p) override {
    gm::PoseStamped_ m;
    m.header(header(s, frame));
    m.pose(msgPose(p));
    person_->write(&m);
  }
  void sendPeople(const Stamp& s, const std::string& frame, const std::vector<Pose3>& poses) override {
    gm::PoseArray_ m;
    m.header(header(s, frame));
    for (const auto& p : poses) m.poses().push_back(msgPose(p));
    people_->write(&m);
  }
  void sendMap(const Grid& g) override {
    nav_msgs::msg::dds_::OccupancyGrid_ m;
    m.header(header(g.stamp, g.frame));
    m.info().map_load_time(msgTime(g.load_time));
    m.info().resolution(g.resolution);
    m.info().width(g.width);
    m.info().height(g.height);
    m.info().origin(msgPose(g.origin));
    m.data(g.data);
    map_->write(&m);
  }
  void sendSelectTarget(const std::string& id) override {
    std_msgs::msg::dds_::String_ m;
    m.data(id);
    select_->write(&m);
  }
  void sendSelectPoint(const Stamp& s, const std::string& frame, double x, double y) override {
    gm::PointStamped_ m;
    m.header(header(s, frame));
    m.point().x(x);
    m.point().y(y);
    select_point_->write(&m);
  }
  void sendOdom(const Stamp& s, const std::string& frame, const Pose3& p) override {
    nav_msgs::msg::dds_::Odometry_ m;
    m.header(header(s, frame));
    m.child_frame_id("base_link");
    m.pose().pose(msgPose(p));
    odom_->write(&m);
  }
  void sendClock(const Stamp& s) override {
    rosgraph_msgs::msg::dds_::Clock_ m;
    m.clock(msgTime(s));
    clock_->write(&m);
  }
  int matched(const std::string& topic) override {
    if (auto w = writers_.find(topic); w != writers_.end()) {
      dds::PublicationMatchedStatus st;
      w->second->get_publication_matched_status(st);
      return st.current_count;
    }
    if (auto r = readers_.find(topic); r != readers_.end()) {
      dds::SubscriptionMatchedStatus st;
      r->second->get_subscription_matched_status(st);
      return st.current_count;
    }
    return 0;
  }

 private:
  template <class PubSub>
  dds::Topic* topic(const std::string& name) {
    dds::TypeSupport type(new PubSub());
    type.register_type(pp_);  // registered under the IDL's name: pkg::msg::dds_::Type_
    dds::Topic* t = pp_->create_topic("rt" + name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!t) throw std::runtime_error("Fast DDS: create_topic rt" + name + " failed");
    return t;
  }
  template <class PubSub>
  dds::DataWriter* writer(const std::string& name, Qos q) {
    if (name.empty()) return nullptr;
    dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
    apply(wq, q);
    wq.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;  // large maps go out in fragments
    dds::DataWriter* w = pub_->create_datawriter(topic<PubSub>(name), wq);
    if (!w) throw std::runtime_error("Fast DDS: create_datawriter rt" + name + " failed");
    writers_[name] = w;
    return w;
  }
  template <class PubSub, class T>
  void reader(const std::string& name, Qos q, std::function<void(const T&)> on_sample) {
    if (name.empty()) return;
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    apply(rq, q);
    listeners_.push_back(std::make_unique<Listener<T>>(std::move(on_sample)));
    dds::DataReader* r = sub_->create_datareader(topic<PubSub>(name), rq, listeners_.back().get());
    if (!r) throw std::runtime_error("Fast DDS: create_datareader rt" + name + " failed");
    readers_[name] = r;
  }

  void writeTf(dds::DataWriter* w, const std::vector<Transform>& ts) {
    tf2_msgs::msg::dds_::TFMessage_ msg;
    for (const auto& t : ts) {
      gm::TransformStamped_ m;
      m.header(header(t.stamp, t.parent));
      m.child_frame_id(t.child);
      m.transform().translation().x(t.pose.x);
      m.transform().translation().y(t.pose.y);
      m.transform().translation().z(t.pose.z);
      m.transform().rotation().x(t.pose.qx);
      m.transform().rotation().y(t.pose.qy);
      m.transform().rotation().z(t.pose.qz);
      m.transform().rotation().w(t.pose.qw);
      msg.transforms().push_back(m);
    }
    w->write(&msg);
  }

  static std::vector<MarkerSeen> markers(const vm::MarkerArray_& a) {
    std::vector<MarkerSeen> out;
    for (const auto& m : a.markers()) {
      MarkerSeen s;
      s.frame = m.header().frame_id();
      s.ns = m.ns();
      s.text = m.text();
      s.id = m.id();
      s.type = m.type();
      s.action = m.action();
      s.pose = pose(m.pose());
      s.scale_x = m.scale().x();
      s.lifetime = m.lifetime().sec() + 1e-9 * m.lifetime().nanosec();
      for (const auto& p : m.points()) s.points.emplace_back(p.x(), p.y());
      s.r = m.color().r(), s.g = m.color().g(), s.b = m.color().b(), s.a = m.color().a();
      out.push_back(std::move(s));
    }
    return out;
  }

  dds::DomainParticipant* pp_ = nullptr;
  dds::Publisher* pub_ = nullptr;
  dds::Subscriber* sub_ = nullptr;
  dds::DataWriter *tf_ = nullptr, *tf_static_ = nullptr, *person_ = nullptr, *people_ = nullptr,
                  *map_ = nullptr;
  dds::DataWriter *select_ = nullptr, *select_point_ = nullptr, *odom_ = nullptr, *clock_ = nullptr;
  std::map<std::string, dds::DataWriter*> writers_;
  std::map<std::string, dds::DataReader*> readers_;
  std::vector<std::unique_ptr<dds::DataReaderListener>> listeners_;
};

}  // namespace

std::unique_ptr<Peer> makePeer(int domain, const PeerTopics& topics) {
  return std::make_unique<FastDdsPeer>(domain, topics);
}

}  // namespace fa_ros2_test

// Debian's Fast DDS 2.9 deletes its statistics readers with the wrong size (RTPSReader::~RTPSReader on a
// StatisticsReaderImpl: ASan's new-delete-type-mismatch, inside libfastrtps). Not ours to fix; the check
// stays on for everything else in sanitizer builds (scripts/sanitize.sh's ASAN_OPTIONS do not set it).
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
