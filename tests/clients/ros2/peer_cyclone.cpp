// The ROS 2 robot on Cyclone DDS (the C API, the same idlc types as fa-bridge): the peer of
// clients_ros2_cyclone_tests. Discovery settings come from CYCLONEDDS_URI (NetnsEnvironment).
#include <dds/dds.h>

#include <atomic>
#include <cstring>
#include <map>
#include <thread>

#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "ros2_rig.hpp"
#include "rosgraph_msgs.h"
#include "std_msgs.h"
#include "tf2_msgs.h"
#include "visualization_msgs.h"

namespace fa_ros2_test {
namespace {

char* mut(const std::string& s) { return const_cast<char*>(s.c_str()); }
builtin_interfaces_msg_dds__Time_ msgTime(const Stamp& s) { return {s.sec, s.nanosec}; }
Stamp stamp(const builtin_interfaces_msg_dds__Time_& t) { return {t.sec, t.nanosec}; }
geometry_msgs_msg_dds__Pose_ msgPose(const Pose3& p) { return {{p.x, p.y, p.z}, {p.qx, p.qy, p.qz, p.qw}}; }
Pose3 pose(const geometry_msgs_msg_dds__Pose_& p) {
  return {p.position.x,    p.position.y,    p.position.z,   p.orientation.x,
          p.orientation.y, p.orientation.z, p.orientation.w};
}

struct Qos {
  int depth;
  bool reliable, transient_local;
};

class CyclonePeer : public Peer {
 public:
  CyclonePeer(int domain, const PeerTopics& t) : pp_(dds_create_participant(domain, nullptr, nullptr)) {
    if (pp_ < 0) throw std::runtime_error(std::string("dds_create_participant: ") + dds_strretcode(pp_));
    waitset_ = dds_create_waitset(pp_);
    // The QoS of tf2_ros's broadcasters, map_server, a tracker, and of subscribers with QoS(10).
    tf_ = endpoint(tf2_msgs_msg_dds__TFMessage__desc, t.tf, {100, true, false}, true);
    tf_static_ = endpoint(tf2_msgs_msg_dds__TFMessage__desc, t.tf_static, {1, true, true}, true);
    person_ = endpoint(geometry_msgs_msg_dds__PoseStamped__desc, t.person, {10, true, false}, true);
    people_ = endpoint(geometry_msgs_msg_dds__PoseArray__desc, t.people, {10, true, false}, true);
    map_ = endpoint(nav_msgs_msg_dds__OccupancyGrid__desc, t.map, {1, true, true}, true);
    select_ = endpoint(std_msgs_msg_dds__String__desc, t.select_target, {10, true, false}, true);
    select_point_ =
        endpoint(geometry_msgs_msg_dds__PointStamped__desc, t.select_point, {10, true, false}, true);
    odom_ = endpoint(nav_msgs_msg_dds__Odometry__desc, t.odom, {10, true, false}, true);
    clock_ = endpoint(rosgraph_msgs_msg_dds__Clock__desc, t.clock, {1, false, false}, true);
    goal_ = endpoint(geometry_msgs_msg_dds__PoseStamped__desc, t.goal, {10, true, false}, false);
    start_goal_ = endpoint(geometry_msgs_msg_dds__PoseStamped__desc, t.start_goal, {10, true, false}, false);
    tree_ = endpoint(visualization_msgs_msg_dds__MarkerArray__desc, t.tree, {10, true, false}, false);
    people_markers_ =
        endpoint(visualization_msgs_msg_dds__MarkerArray__desc, t.people_markers, {10, true, false}, false);
    state_ = endpoint(std_msgs_msg_dds__String__desc, t.state, {1, true, true}, false);
    thread_ = std::thread([this] { receive(); });
  }
  ~CyclonePeer() override {
    stop_ = true;
    thread_.join();
    dds_delete(pp_);
  }
  std::string vendor() const override { return "Cyclone DDS"; }

  void sendTf(const std::vector<Transform>& t) override { writeTf(tf_, t); }
  void sendTfStatic(const std::vector<Transform>& t) override { writeTf(tf_static_, t); }
  void sendPerson(const Stamp& s, const std::string& frame, const Pose3& p) override {
    geometry_msgs_msg_dds__PoseStamped_ m{{msgTime(s), mut(frame)}, msgPose(p)};
    dds_write(person_, &m);
  }
  void sendPeople(const Stamp& s, const std::string& frame, const std::vector<Pose3>& poses) override {
    std::vector<geometry_msgs_msg_dds__Pose_> buf;
    for (const auto& p : poses) buf.push_back(msgPose(p));
    geometry_msgs_msg_dds__PoseArray_ m{};
    m.header = {msgTime(s), mut(frame)};
    m.poses._buffer = buf.data();
    m.poses._length = m.poses._maximum = static_cast<std::uint32_t>(buf.size());
    dds_write(people_, &m);
  }
  void sendMap(const Grid& g) override {
    nav_msgs_msg_dds__OccupancyGrid_ m{};
    m.header = {msgTime(g.stamp), mut(g.frame)};
    m.info.map_load_time = msgTime(g.load_time);
    m.info.resolution = g.resolution;
    m.info.width = g.width;
    m.info.height = g.height;
    m.info.origin = msgPose(g.origin);
    m.data._buffer = const_cast<std::int8_t*>(g.data.data());
    m.data._length = m.data._maximum = static_cast<std::uint32_t>(g.data.size());
    dds_write(map_, &m);
  }
  void sendSelectTarget(const std::string& id) override {
    std_msgs_msg_dds__String_ m{mut(id)};
    dds_write(select_, &m);
  }
  void sendSelectPoint(const Stamp& s, const std::string& frame, double x, double y) override {
    geometry_msgs_msg_dds__PointStamped_ m{{msgTime(s), mut(frame)}, {x, y, 0.0}};
    dds_write(select_point_, &m);
  }
  void sendOdom(const Stamp& s, const std::string& frame, const Pose3& p) override {
    nav_msgs_msg_dds__Odometry_ m{};
    m.header = {msgTime(s), mut(frame)};
    m.child_frame_id = const_cast<char*>("base_link");
    m.pose.pose = msgPose(p);
    dds_write(odom_, &m);
  }
  void sendClock(const Stamp& s) override {
    rosgraph_msgs_msg_dds__Clock_ m{msgTime(s)};
    dds_write(clock_, &m);
  }
  int matched(const std::string& topic) override {
    auto it = by_topic_.find(topic);
    if (it == by_topic_.end()) return 0;
    if (it->second.second) {
      dds_publication_matched_status_t st;
      return dds_get_publication_matched_status(it->second.first, &st) == 0
                 ? static_cast<int>(st.current_count)
                 : 0;
    }
    dds_subscription_matched_status_t st;
    return dds_get_subscription_matched_status(it->second.first, &st) == 0
               ? static_cast<int>(st.current_count)
               : 0;
  }

 private:
  dds_entity_t endpoint(const dds_topic_descriptor_t& type, const std::string& topic, Qos q, bool writer) {
    if (topic.empty()) return 0;
    const std::string name = "rt" + topic;
    const dds_entity_t tp = dds_create_topic(pp_, &type, name.c_str(), nullptr, nullptr);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
    dds_qset_reliability(qos, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_durability(qos, q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    const dds_entity_t e =
        writer ? dds_create_writer(pp_, tp, qos, nullptr) : dds_create_reader(pp_, tp, qos, nullptr);
    dds_delete_qos(qos);
    if (tp < 0 || e < 0) throw std::runtime_error("cannot create a Cyclone endpoint on " + name);
    by_topic_[topic] = {e, writer};
    if (!writer) dds_waitset_attach(waitset_, dds_create_readcondition(e, DDS_ANY_STATE), e);
    return e;
  }

  void writeTf(dds_entity_t w, const std::vector<Transform>& ts) {
    std::vector<geometry_msgs_msg_dds__TransformStamped_> buf;
    for (const auto& t : ts) {
      geometry_msgs_msg_dds__TransformStamped_ m{};
      m.header = {msgTime(t.stamp), mut(t.parent)};
      m.child_frame_id = mut(t.child);
      m.transform.translation = {t.pose.x, t.pose.y, t.pose.z};
      m.transform.rotation = {t.pose.qx, t.pose.qy, t.pose.qz, t.pose.qw};
      buf.push_back(m);
    }
    tf2_msgs_msg_dds__TFMessage_ msg{};
    msg.transforms._buffer = buf.data();
    msg.transforms._length = msg.transforms._maximum = static_cast<std::uint32_t>(buf.size());
    dds_write(w, &msg);
  }

  template <class T, class F>
  void take(dds_entity_t reader, F&& handle) {
    if (!reader) return;
    for (;;) {
      void* buf[8] = {};
      dds_sample_info_t info[8];
      const dds_return_t n = dds_take(reader, buf, info, 8, 8);
      if (n <= 0) return;
      {
        std::lock_guard l(mutex_);
        for (int i = 0; i < n; ++i) {
          if (info[i].valid_data) handle(*static_cast<const T*>(buf[i]));
        }
      }
      dds_return_loan(reader, buf, n);
    }
  }

  static std::vector<MarkerSeen> markers(const visualization_msgs_msg_dds__MarkerArray_& a) {
    std::vector<MarkerSeen> out;
    for (std::uint32_t i = 0; i < a.markers._length; ++i) {
      const auto& m = a.markers._buffer[i];
      MarkerSeen s;
      s.frame = m.header.frame_id;
      s.ns = m.ns;
      s.text = m.text;
      s.id = m.id;
      s.type = m.type;
      s.action = m.action;
      s.pose = pose(m.pose);
      s.scale_x = m.scale.x;
      s.lifetime = m.lifetime.sec + 1e-9 * m.lifetime.nanosec;
      for (std::uint32_t k = 0; k < m.points._length; ++k)
        s.points.emplace_back(m.points._buffer[k].x, m.points._buffer[k].y);
      s.r = m.color.r, s.g = m.color.g, s.b = m.color.b, s.a = m.color.a;
      out.push_back(std::move(s));
    }
    return out;
  }

  void receive() {
    auto goal = [](std::vector<GoalSeen>& into) {
      return [&into](const geometry_msgs_msg_dds__PoseStamped_& m) {
        into.push_back({stamp(m.header.stamp), m.header.frame_id, pose(m.pose), stampNow().seconds()});
      };
    };
    while (!stop_) {
      dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(20));
      take<geometry_msgs_msg_dds__PoseStamped_>(goal_, goal(seen_.goals));
      take<geometry_msgs_msg_dds__PoseStamped_>(start_goal_, goal(seen_.start_goals));
      take<std_msgs_msg_dds__String_>(
          state_, [this](const std_msgs_msg_dds__String_& m) { seen_.states.push_back(m.data); });
      take<visualization_msgs_msg_dds__MarkerArray_>(
          tree_, [this](const auto& m) { seen_.trees.push_back(markers(m)); });
      take<visualization_msgs_msg_dds__MarkerArray_>(
          people_markers_, [this](const auto& m) { seen_.people.push_back(markers(m)); });
    }
  }

  dds_entity_t pp_;
  dds_entity_t waitset_ = 0;
  dds_entity_t tf_ = 0, tf_static_ = 0, person_ = 0, people_ = 0, map_ = 0, select_ = 0, select_point_ = 0;
  dds_entity_t odom_ = 0, clock_ = 0, goal_ = 0, start_goal_ = 0, tree_ = 0, people_markers_ = 0, state_ = 0;
  std::map<std::string, std::pair<dds_entity_t, bool>> by_topic_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace

std::unique_ptr<Peer> makePeer(int domain, const PeerTopics& topics) {
  return std::make_unique<CyclonePeer>(domain, topics);
}

}  // namespace fa_ros2_test
