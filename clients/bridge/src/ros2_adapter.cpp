// The ROS 2 mode: a plain Cyclone DDS participant that follows ROS 2's conventions (ros2_names.hpp), so ROS 2
// nodes on any DDS-based RMW see it as a peer. tf from /tf and /tf_static into TfBuffer, the person as
// PoseStamped or PoseArray, the robot's /map; the goal on goal_pose for nav2, the state, the tree for rviz2.
// The rules are BridgeCore's and TfInputs' (ROS-free); this file only turns DDS samples into their inputs and
// their outputs into samples. One thread: a waitset wakes it for data, at most 5 ms apart for the ticks.
#include "followahead/bridge/ros2_adapter.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <optional>

#include "followahead/bridge/bridge_core.hpp"
#include "followahead/bridge/markers.hpp"
#include "followahead/bridge/ros2_names.hpp"
#include "followahead/bridge/ros2_params.hpp"
#include "followahead/bridge/tf_buffer.hpp"
#include "followahead/bridge/tf_inputs.hpp"
#include "followahead/client/client.hpp"
// idlc's output for clients/bridge/idl/*.idl (generated at build time).
#include "geometry_msgs.h"
#include "nav_msgs.h"
#include "rosgraph_msgs.h"
#include "std_msgs.h"
#include "tf2_msgs.h"
#include "visualization_msgs.h"

namespace followahead::bridge {
namespace {

using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using PoseArray = geometry_msgs_msg_dds__PoseArray_;
using PointStamped = geometry_msgs_msg_dds__PointStamped_;
using TFMessage = tf2_msgs_msg_dds__TFMessage_;
using OccupancyGrid = nav_msgs_msg_dds__OccupancyGrid_;
using Odometry = nav_msgs_msg_dds__Odometry_;
using StringMsg = std_msgs_msg_dds__String_;
using Marker = visualization_msgs_msg_dds__Marker_;
using MarkerArray = visualization_msgs_msg_dds__MarkerArray_;
using ClockMsg = rosgraph_msgs_msg_dds__Clock_;
using TimeMsg = builtin_interfaces_msg_dds__Time_;

const char* str(const char* s) { return s ? s : ""; }
char* mut(const std::string& s) { return const_cast<char*>(s.c_str()); }
char* empty() { return const_cast<char*>(""); }

ros2::Time timeOf(const TimeMsg& t) { return {t.sec, t.nanosec}; }
TimeMsg timeMsg(double seconds) {
  const ros2::Time t = ros2::fromSeconds(seconds);
  return {t.sec, t.nanosec};
}

double yawOf(const geometry_msgs_msg_dds__Quaternion_& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs_msg_dds__Quaternion_ quaternionOf(double yaw) {
  return {0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw)};
}

RawPose rawPose(const geometry_msgs_msg_dds__Pose_& p) {
  return {p.position.x,    p.position.y,    p.position.z,   p.orientation.x,
          p.orientation.y, p.orientation.z, p.orientation.w};
}

/// Tells the log at most once per `period` s per key (a tracker sending NaN at 30 Hz says it once).
class Throttle {
 public:
  explicit Throttle(std::ostream& log, double period = 2.0) : log_(log), period_(period) {}
  void say(const std::string& key, const std::string& text) {
    const double now =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    auto [it, fresh] = last_.try_emplace(key, now);
    if (!fresh && now - it->second < period_) return;
    it->second = now;
    log_ << "fa-bridge: " << text << std::endl;
  }

 private:
  std::ostream& log_;
  double period_;
  std::map<std::string, double> last_;
};

/// The participant and everything made from it (dds_delete of the participant deletes its children).
class Participant {
 public:
  explicit Participant(int domain)
      : pp_(dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr)) {
    if (pp_ < 0) {
      throw std::runtime_error(std::string("cannot create a DDS participant on domain ") +
                               std::to_string(domain) + ": " + dds_strretcode(pp_) +
                               " (check CYCLONEDDS_URI)");
    }
  }
  ~Participant() { dds_delete(pp_); }
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t get() const { return pp_; }

  /// A reader or writer on DDS topic `dds_name` with ROS 2's QoS `q`, in the XCDR1 encoding ROS 2's RMWs use.
  dds_entity_t endpoint(const dds_topic_descriptor_t& type, const std::string& dds_name, ros2::Qos q,
                        bool writer) {
    const dds_entity_t topic = dds_create_topic(pp_, &type, dds_name.c_str(), nullptr, nullptr);
    if (topic < 0)
      throw std::runtime_error("cannot create DDS topic " + dds_name + ": " + dds_strretcode(topic));
    std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)> qos(dds_create_qos(), &dds_delete_qos);
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.depth);
    dds_qset_reliability(qos.get(), q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_durability(qos.get(),
                        q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(qos.get(), 1, &xcdr1);
    const dds_entity_t e = writer ? dds_create_writer(pp_, topic, qos.get(), nullptr)
                                  : dds_create_reader(pp_, topic, qos.get(), nullptr);
    if (e < 0)
      throw std::runtime_error("cannot create a DDS endpoint on " + dds_name + ": " + dds_strretcode(e));
    return e;
  }

 private:
  dds_entity_t pp_;
};

/// Takes every sample waiting in `reader` (loaned, returned after `handle`).
template <class T, class F>
void takeAll(dds_entity_t reader, F&& handle) {
  constexpr int kBatch = 16;
  for (;;) {
    void* buf[kBatch] = {};
    dds_sample_info_t info[kBatch];
    const dds_return_t n = dds_take(reader, buf, info, kBatch, kBatch);
    if (n <= 0) return;
    struct Loan {
      dds_entity_t reader;
      void** buf;
      int n;
      ~Loan() { dds_return_loan(reader, buf, n); }
    } loan{reader, buf, n};
    for (int i = 0; i < n; ++i) {
      if (info[i].valid_data) handle(*static_cast<const T*>(buf[i]));
    }
    if (n < kBatch) return;
  }
}

/// ROS-free markers as a MarkerArray sample; the sample points into `specs` and its own storage, so both
/// must outlive the dds_write.
class MarkerSample {
 public:
  MarkerSample(const std::vector<MarkerSpec>& specs, const std::string& frame, double stamp,
               double lifetime) {
    const TimeMsg t = timeMsg(stamp);
    const ros2::Time life = ros2::fromSeconds(lifetime);
    points_.resize(specs.size());
    markers_.resize(specs.size());
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const MarkerSpec& s = specs[i];
      Marker& m = markers_[i];
      std::memset(&m, 0, sizeof m);
      m.header.stamp = t;
      m.header.frame_id = mut(frame);
      m.ns = mut(s.ns);
      m.id = s.id;
      m.type = s.type;
      m.action = s.action;
      m.pose.position = {s.position.x, s.position.y, s.position.z};
      m.pose.orientation = quaternionOf(s.yaw);
      m.scale = {s.scale.x, s.scale.y, s.scale.z};
      m.color = {s.colour.r, s.colour.g, s.colour.b, s.colour.a};
      if (s.action != MarkerSpec::DeleteAll) m.lifetime = {life.sec, life.nanosec};
      for (const auto& p : s.points) points_[i].push_back({p.x, p.y, p.z});
      m.points._buffer = points_[i].data();
      m.points._length = m.points._maximum = static_cast<std::uint32_t>(points_[i].size());
      m.texture_resource = empty();
      m.texture.header.frame_id = empty();
      m.texture.format = empty();
      m.text = mut(s.text);
      m.mesh_resource = empty();
      m.mesh_file.filename = empty();
    }
    std::memset(&array_, 0, sizeof array_);
    array_.markers._buffer = markers_.data();
    array_.markers._length = array_.markers._maximum = static_cast<std::uint32_t>(markers_.size());
  }
  const MarkerArray* get() const { return &array_; }

 private:
  std::vector<std::vector<geometry_msgs_msg_dds__Point_>> points_;
  std::vector<Marker> markers_;
  MarkerArray array_;
};

double systemNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

class Ros2Node {
 public:
  Ros2Node(BridgeSettings s, BridgeSetup setup, ros2::RosArguments args, std::ostream& log)
      : s_(std::move(s)),
        setup_(std::move(setup)),
        args_(std::move(args)),
        core_(setup_.core),
        client_(setup_.client),
        log_(log),
        warn_(log),
        map_frame_(setup_.core.map_frame),
        inputs_(core_, tf_, s_.ros.base_frame, s_.ros.transform_wait,
                [this](const std::string& line) { warn_.say(line.substr(0, line.find(':')), line); }),
        dds_(s_.ros.domain_id) {}

  int run(const std::atomic<bool>& stop);

 private:
  // The fully qualified ROS 2 name of a topic setting ("" = off), after the --ros-args remaps.
  std::string topic(const std::string& name) const {
    if (name.empty()) return "";
    const std::string& ns = s_.ros.ros_namespace;
    return ros2::remapTopic(ros2::resolveTopic(name, ns, s_.ros.node_name), args_, ns, s_.ros.node_name);
  }
  dds_entity_t reader(const dds_topic_descriptor_t& type, const std::string& name, ros2::Qos q) {
    if (name.empty()) return 0;
    const dds_entity_t r = dds_.endpoint(type, ros2::ddsTopic(name), q, /*writer=*/false);
    const dds_entity_t cond = dds_create_readcondition(r, DDS_ANY_STATE);
    dds_waitset_attach(waitset_, cond, static_cast<dds_attach_t>(r));
    return r;
  }
  dds_entity_t writer(const dds_topic_descriptor_t& type, const std::string& name, ros2::Qos q) {
    if (name.empty()) return 0;
    return dds_.endpoint(type, ros2::ddsTopic(name), q, /*writer=*/true);
  }
  double now() const { return s_.ros.use_sim_time ? sim_now_ : systemNow(); }

  void takeInputs(double now);
  void onTf(const TFMessage& m, bool is_static);
  void onOdom(const Odometry& m, double now);
  void onMap(const OccupancyGrid& m, double now);
  void tick(double now);
  void publishState(const State& state);

  BridgeSettings s_;
  BridgeSetup setup_;
  ros2::RosArguments args_;
  BridgeCore core_;
  client::Client client_;
  std::ostream& log_;
  Throttle warn_;
  std::string map_frame_;
  TfBuffer tf_;
  TfInputs inputs_;
  Participant dds_;
  dds_entity_t waitset_ = 0;
  dds_entity_t rd_tf_ = 0, rd_tf_static_ = 0, rd_odom_ = 0, rd_person_ = 0, rd_people_ = 0, rd_map_ = 0;
  dds_entity_t rd_select_ = 0, rd_select_point_ = 0, rd_clock_ = 0;
  dds_entity_t wr_goal_ = 0, wr_start_goal_ = 0, wr_tree_ = 0, wr_people_ = 0, wr_state_ = 0;
  double sim_now_ = 0.0;
  bool start_goal_due_ = true;            // the next goal starts a run (start_goal_topic)
  std::optional<PoseStamped> last_goal_;  // the goal out last, while following (for late goal readers) ...
  std::string last_goal_frame_;           // ... and the frame name its header points to
  uint32_t goal_readers_seen_ = 0;        // goal readers ever matched, as of the last tick
  uint32_t start_readers_seen_ = 0;       // start-goal readers ever matched, as of the last tick
};

void Ros2Node::onTf(const TFMessage& m, bool is_static) {
  for (std::uint32_t i = 0; i < m.transforms._length; ++i) {
    const auto& t = m.transforms._buffer[i];
    StampedTransform st;
    st.parent = str(t.header.frame_id);
    st.child = str(t.child_frame_id);
    const ros2::Time stamp = timeOf(t.header.stamp);
    st.stamp_ns = ros2::toNanoseconds(stamp);
    const auto& v = t.transform.translation;
    const auto& q = t.transform.rotation;
    st.transform.translation = {v.x, v.y, v.z};
    st.transform.rotation = Eigen::Quaterniond(q.w, q.x, q.y, q.z);
    std::string why =
        ros2::valid(stamp) ? tf_.add(std::move(st), is_static) : "a transform stamp with nanosec >= 1e9";
    if (!why.empty())
      warn_.say("tf " + why, std::string(is_static ? "/tf_static" : "/tf") + ": refused " + why);
  }
}

void Ros2Node::onOdom(const Odometry& m, double now) {
  const ros2::Time stamp = timeOf(m.header.stamp);
  if (ros2::isZero(stamp) || !ros2::valid(stamp)) {
    core_.refuseRobotPose("odometry without a stamp", "odometry with a zero or invalid stamp", now);
    return;
  }
  const auto& p = m.pose.pose;
  const auto r = core_.addOdom(
      {ros2::toSeconds(stamp), {p.position.x, p.position.y, yawOf(p.orientation)}, str(m.header.frame_id)},
      now);
  if (r.status == InputStatus::Refused) warn_.say("odom", "odometry refused: " + r.why);
}

void Ros2Node::onMap(const OccupancyGrid& m, double now) {
  MapInput in;
  in.frame = str(m.header.frame_id);
  in.stamp = ros2::toSeconds(timeOf(m.header.stamp));
  in.load_time = ros2::toSeconds(timeOf(m.info.map_load_time));
  auto& g = in.grid;
  g.resolution = m.info.resolution;
  const std::uint64_t cells = static_cast<std::uint64_t>(m.info.width) * m.info.height;
  g.width = static_cast<int>(std::min<std::uint32_t>(m.info.width, 1u << 30));
  g.height = static_cast<int>(std::min<std::uint32_t>(m.info.height, 1u << 30));
  g.origin = {m.info.origin.position.x, m.info.origin.position.y, yawOf(m.info.origin.orientation)};
  // A size that does not match the cells is refused by the core; do not copy a huge buffer for that.
  if (cells == m.data._length) g.data.assign(m.data._buffer, m.data._buffer + m.data._length);
  const auto r = core_.addMap(std::move(in), now);
  if (r.status == InputStatus::Refused) {
    log_ << "fa-bridge: map refused: " << r.reason << " (" << r.why << ")" << std::endl;
  } else if (r.status == InputStatus::Ignored) {
    log_ << "fa-bridge: map: " << r.why << std::endl;
  } else {
    log_ << "fa-bridge: new map (" << m.info.width << " x " << m.info.height << " at " << m.info.resolution
         << " m): uploading as '" << core_.mapSync()->id() << "'" << std::endl;
  }
}

void Ros2Node::takeInputs(double now) {
  if (rd_clock_) {
    takeAll<ClockMsg>(rd_clock_, [&](const ClockMsg& c) { sim_now_ = ros2::toSeconds(timeOf(c.clock)); });
  }
  takeAll<TFMessage>(rd_tf_static_, [&](const TFMessage& m) { onTf(m, true); });
  takeAll<TFMessage>(rd_tf_, [&](const TFMessage& m) { onTf(m, false); });
  if (rd_odom_) takeAll<Odometry>(rd_odom_, [&](const Odometry& m) { onOdom(m, now); });
  auto person = [&](const std_msgs_msg_dds__Header_& h, PersonMessage msg) {
    const ros2::Time stamp = timeOf(h.stamp);
    msg.stamp_valid = ros2::valid(stamp);
    msg.stamp_ns = ros2::toNanoseconds(stamp);
    msg.frame = str(h.frame_id);
    inputs_.addPerson(std::move(msg), now);
  };
  if (rd_person_) {
    takeAll<PoseStamped>(rd_person_, [&](const PoseStamped& m) {
      PersonMessage msg;
      msg.poses.push_back(rawPose(m.pose));
      person(m.header, std::move(msg));
    });
  }
  if (rd_people_) {
    takeAll<PoseArray>(rd_people_, [&](const PoseArray& m) {
      PersonMessage msg;
      msg.array = true;
      for (std::uint32_t i = 0; i < m.poses._length; ++i) msg.poses.push_back(rawPose(m.poses._buffer[i]));
      person(m.header, std::move(msg));
    });
  }
  if (rd_map_) takeAll<OccupancyGrid>(rd_map_, [&](const OccupancyGrid& m) { onMap(m, now); });
  if (rd_select_) {
    takeAll<StringMsg>(rd_select_, [&](const StringMsg& m) {
      log_ << "fa-bridge: " << core_.selectTarget(str(m.data), now).why << std::endl;
    });
  }
  if (rd_select_point_) {
    takeAll<PointStamped>(rd_select_point_, [&](const PointStamped& m) {
      const auto r = inputs_.selectTargetNear(str(m.header.frame_id), m.point.x, m.point.y, m.point.z, now);
      log_ << "fa-bridge: " << (r.status == InputStatus::Refused ? "target point refused: " : "") << r.why
           << std::endl;
    });
  }
  inputs_.retryWaiting(now);
}

void Ros2Node::publishState(const State& state) {
  const std::string text = state.text();
  StringMsg msg{mut(text)};
  dds_write(wr_state_, &msg);
}

void Ros2Node::tick(double now) {
  // The map upload first: a large one takes a while, and the robot pose looked up before it would have aged
  // by then (a SLAM map updated every few seconds would flash "stale" at each upload).
  std::optional<std::string> map_event;
  if (const client::OccupancyGridMap* grid = core_.mapUploadDue(now)) {
    client::CallOptions call;
    call.deadline = setup_.map_upload_timeout;
    const auto r = client_.putMap(core_.mapSync()->id(), *grid, call);
    now = std::max(now, this->now());
    core_.finishMapUpload(r, now);
    map_event = core_.mapSync()->detail();
    takeInputs(now);  // what arrived meanwhile (tf above all)
  }
  if (s_.ros.robot_pose == "tf") inputs_.lookUpRobotPose(now);
  bool answered = false;
  PlanFunction plan = [&](const client::PlanRequest& r) {
    client::CallOptions call;
    call.deadline = setup_.core.call_deadline;
    auto res = client_.plan(r, call);
    answered = static_cast<bool>(res);
    return res;
  };
  TickOutput out = core_.tick(now, plan, [this] { return this->now(); });
  out.map_event = map_event;
  const double lifetime = s_.ros.marker_lifetime;
  if (wr_people_) {
    const auto specs = peopleMarkers(core_);
    dds_write(wr_people_, MarkerSample(specs, map_frame_, now, lifetime).get());
  }
  if (out.map_event) log_ << "fa-bridge: " << *out.map_event << std::endl;
  if (out.state) {
    publishState(*out.state);
    log_ << "fa-bridge: state: " << out.state->text() << (out.detail.empty() ? "" : " (" + out.detail + ")")
         << std::endl;
    if (out.state->mode != Mode::Following) start_goal_due_ = true;
  }
  if (out.hold) {
    start_goal_due_ = true;
    // A held robot has no plan to show. ROS 2 has no topic to cancel nav2's goal (actions are services):
    // the base stops at the last goal, at most a few metres away.
    if (wr_tree_) dds_write(wr_tree_, MarkerSample(deleteAllMarkers(), map_frame_, now, lifetime).get());
  }
  if (out.hold || core_.state().mode != Mode::Following) last_goal_.reset();
  // Goals are volatile and an unchanged goal is not sent again, so a goal reader that matched after the goal
  // went out (nav2 started late; discovery finishing after the first plan) would wait for the person to move.
  // It gets the current goal.
  dds_publication_matched_status_t matched{};
  if (dds_get_publication_matched_status(wr_goal_, &matched) == DDS_RETCODE_OK) {
    if (matched.total_count > goal_readers_seen_ && last_goal_ && !out.goal)
      dds_write(wr_goal_, &*last_goal_);
    goal_readers_seen_ = matched.total_count;
  }
  // Discovery is two one-way handshakes: the robot's reader can know the start-goal writer before the writer
  // knows the reader, so the run's start goal can go out to nobody (and nav2 started late never starts). A
  // start-goal reader new since the last tick starts the run on the current goal.
  if (wr_start_goal_ && dds_get_publication_matched_status(wr_start_goal_, &matched) == DDS_RETCODE_OK) {
    if (matched.total_count > start_readers_seen_) {
      if (out.goal)
        start_goal_due_ = true;
      else if (last_goal_)
        dds_write(wr_start_goal_, &*last_goal_);
    }
    start_readers_seen_ = matched.total_count;
  }
  if (out.goal) {
    PoseStamped g{};
    // Stamped with the time the goal was planned for (nav2's GoalUpdater takes only goals newer than the
    // one it runs).
    g.header.stamp = timeMsg(out.goal->stamp);
    g.header.frame_id = mut(out.goal->frame);
    g.pose.position = {out.goal->pose.x, out.goal->pose.y, 0.0};
    g.pose.orientation = quaternionOf(out.goal->pose.theta);
    if (wr_start_goal_ && start_goal_due_) dds_write(wr_start_goal_, &g);
    start_goal_due_ = false;
    dds_write(wr_goal_, &g);
    last_goal_frame_ = out.goal->frame;
    last_goal_ = g;
    last_goal_->header.frame_id = mut(last_goal_frame_);
  }
  if (answered && core_.lastAnswer() && !out.hold && wr_tree_) {
    const auto specs = treeMarkers(*core_.lastAnswer(), setup_.core.options.robot_radius.value_or(0.3));
    dds_write(wr_tree_, MarkerSample(specs, map_frame_, now, lifetime).get());
  }
}

int Ros2Node::run(const std::atomic<bool>& stop) {
  const auto& r = s_.ros;
  waitset_ = dds_create_waitset(dds_.get());
  const ros2::Qos person_qos = r.sensor_qos ? ros2::kSensorQos : ros2::kDefaultQos;
  const std::string tf = topic(r.tf_topic), tf_static = topic(r.tf_static_topic);
  const std::string person = topic(r.person_topic), people = topic(r.people_topic), map = topic(r.map_topic);
  const std::string goal = topic(r.goal_topic), state = topic(r.state_topic), tree = topic(r.tree_topic);
  rd_tf_ = reader(tf2_msgs_msg_dds__TFMessage__desc, tf, ros2::kTfQos);
  rd_tf_static_ = reader(tf2_msgs_msg_dds__TFMessage__desc, tf_static, ros2::kTfStaticQos);
  if (r.robot_pose == "odom")
    rd_odom_ = reader(nav_msgs_msg_dds__Odometry__desc, topic(r.odom_topic), ros2::kDefaultQos);
  rd_person_ = reader(geometry_msgs_msg_dds__PoseStamped__desc, person, person_qos);
  rd_people_ = reader(geometry_msgs_msg_dds__PoseArray__desc, people, person_qos);
  if (setup_.core.upload_map) rd_map_ = reader(nav_msgs_msg_dds__OccupancyGrid__desc, map, ros2::kLatchedQos);
  rd_select_ = reader(std_msgs_msg_dds__String__desc, topic(r.select_target_topic), ros2::kDefaultQos);
  rd_select_point_ = reader(geometry_msgs_msg_dds__PointStamped__desc, topic(r.select_target_point_topic),
                            ros2::kDefaultQos);
  if (r.use_sim_time)
    rd_clock_ = reader(rosgraph_msgs_msg_dds__Clock__desc, topic(r.clock_topic), ros2::kClockQos);
  wr_goal_ = writer(geometry_msgs_msg_dds__PoseStamped__desc, goal, ros2::kDefaultQos);
  wr_start_goal_ =
      writer(geometry_msgs_msg_dds__PoseStamped__desc, topic(r.start_goal_topic), ros2::kDefaultQos);
  wr_tree_ = writer(visualization_msgs_msg_dds__MarkerArray__desc, tree, ros2::kDefaultQos);
  wr_people_ =
      writer(visualization_msgs_msg_dds__MarkerArray__desc, topic(r.people_markers_topic), ros2::kDefaultQos);
  // Latched, like ROS 1's: `ros2 topic echo` started later still shows the current state.
  wr_state_ = writer(std_msgs_msg_dds__String__desc, state, ros2::kLatchedQos);
  if (!wr_goal_ || !wr_state_) throw std::invalid_argument("goal_topic and state_topic must not be empty");
  publishState(core_.state());

  auto shown = [](const std::string& t) { return t.empty() ? std::string("(off)") : t; };
  log_ << "fa-bridge: ROS 2 node " << topic("~") << " on DDS domain " << r.domain_id << ": robot pose "
       << (r.robot_pose == "tf"
               ? "tf " + map_frame_ + " -> " + r.base_frame + " (" + tf + ", " + tf_static + ")"
               : "odometry on " + topic(r.odom_topic))
       << ", people on " << shown(person) << " + " << shown(people) << ", map "
       << (setup_.core.upload_map ? map + " uploaded as '" + *setup_.core.map_id + "'"
           : setup_.core.map_id   ? "'" + *setup_.core.map_id + "' on the service"
                                  : std::string("none (free space)"))
       << " -> goals on " << goal
       << (wr_start_goal_ ? " (runs start on " + topic(r.start_goal_topic) + ")" : "") << ", state on "
       << state << ", tree on " << shown(tree) << ", server " << s_.server
       << (r.use_sim_time ? " (sim time on " + topic(r.clock_topic) + ")" : "") << std::endl;

  const double period = setup_.core.period;
  double next = -1.0, last_now = -1.0;
  bool waiting_for_clock_logged = false;
  while (!stop.load()) {
    dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(5));
    const double t_in = now();
    takeInputs(t_in);
    const double t = now();
    if (r.use_sim_time && t == 0.0) {
      if (!waiting_for_clock_logged) log_ << "fa-bridge: waiting for " << topic(r.clock_topic) << std::endl;
      waiting_for_clock_logged = true;
      continue;
    }
    if (last_now >= 0.0 && t < last_now - 1e-6) {
      // A bag played again, a clock stepped back: everything stamped is from another timeline.
      log_ << "fa-bridge: time jumped back from " << last_now << " to " << t << ": starting over"
           << std::endl;
      core_.resetTime();
      inputs_.clear();
      tf_.clear();
      next = -1.0;
    }
    last_now = t;
    if (next >= 0.0 && t < next) continue;
    next = next < 0.0 ? t + period : next + period;
    if (next <= t) next = t + period;  // fell behind (a slow call, a jump forward): no burst of ticks
    tick(t);
  }
  return 0;
}

}  // namespace

int runRos2(BridgeSettings settings, const std::set<std::string>& explicit_keys,
            const std::vector<std::string>& ros_args, std::ostream& log, const std::atomic<bool>& stop) {
  try {
    ros2::RosArguments args = ros2::parseRosArguments(ros_args);
    for (const auto& w : ros2::applyRosArguments(args, settings, explicit_keys))
      log << "fa-bridge: " << w << '\n';
    settings.ros.ros_namespace = ros2::canonicalNamespace(settings.ros.ros_namespace);
    const std::string fq_node =
        (settings.ros.ros_namespace == "/" ? "" : settings.ros.ros_namespace) + "/" + settings.ros.node_name;
    if (settings.upload_map && settings.map_id.empty()) settings.map_id = mapIdFromNodeName(fq_node);
    BridgeSetup setup = makeSetup(settings);
    if (settings.ros.robot_pose == "tf") {
      setup.core.robot_pose_name = "transform " + setup.core.map_frame + " -> " + settings.ros.base_frame;
    }
    // Every topic name is checked before DDS starts.
    for (const std::string* t :
         {&settings.ros.tf_topic, &settings.ros.tf_static_topic, &settings.ros.person_topic,
          &settings.ros.people_topic, &settings.ros.map_topic, &settings.ros.goal_topic,
          &settings.ros.state_topic, &settings.ros.tree_topic, &settings.ros.people_markers_topic,
          &settings.ros.select_target_topic, &settings.ros.select_target_point_topic,
          &settings.ros.odom_topic, &settings.ros.clock_topic, &settings.ros.start_goal_topic}) {
      if (!t->empty()) ros2::resolveTopic(*t, settings.ros.ros_namespace, settings.ros.node_name);
    }
    std::unique_ptr<Ros2Node> node;
    try {
      node = std::make_unique<Ros2Node>(std::move(settings), std::move(setup), std::move(args), log);
    } catch (const std::runtime_error& e) {
      log << "fa-bridge: " << e.what() << std::endl;
      return 1;
    }
    return node->run(stop);
  } catch (const std::invalid_argument& e) {
    log << "fa-bridge: " << e.what() << std::endl;
    return 2;
  } catch (const std::runtime_error& e) {
    log << "fa-bridge: " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace followahead::bridge
