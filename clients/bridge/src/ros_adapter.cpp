// The ROS 1 node: tf2 for the robot and person poses, the tracker's PoseStamped / PoseArray, the robot's
// /map, goals to move_base, the state and the search tree for rviz. The rules are BridgeCore's and
// TfInputs' (ROS-free, shared with the ROS 2 mode); this file only turns messages into their inputs, tf2's
// answers into TfLookup, and the outputs into messages.
#include "followahead/bridge/ros_adapter.hpp"

#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>

#include <actionlib_msgs/GoalID.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2/exceptions.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "followahead/bridge/bridge_core.hpp"
#include "followahead/bridge/markers.hpp"
#include "followahead/bridge/tf_inputs.hpp"
#include "followahead/client/client.hpp"

namespace followahead::bridge {
namespace {

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion quaternionOf(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

geometry_msgs::Point point(double x, double y, double z = 0.05) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

std_msgs::ColorRGBA colour(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

/// The ROS-free markers (markers.hpp) as ROS 1 messages in `frame` at `stamp`, each living `lifetime` s (so a
/// tree that is not renewed, after a hold or a dead node, vanishes from rviz).
visualization_msgs::MarkerArray toMessage(const std::vector<MarkerSpec>& specs, const std::string& frame,
                                          const ros::Time& stamp, double lifetime) {
  visualization_msgs::MarkerArray out;
  for (const auto& s : specs) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = s.ns;
    m.id = s.id;
    m.type = s.type;
    m.action = s.action;
    if (s.action == MarkerSpec::DeleteAll) {
      out.markers.push_back(m);
      continue;
    }
    m.pose.position = point(s.position.x, s.position.y, s.position.z);
    m.pose.orientation = quaternionOf(s.yaw);
    m.scale.x = s.scale.x;
    m.scale.y = s.scale.y;
    m.scale.z = s.scale.z;
    m.color = colour(s.colour.r, s.colour.g, s.colour.b, s.colour.a);
    m.lifetime = ros::Duration(lifetime);
    for (const auto& p : s.points) m.points.push_back(point(p.x, p.y, p.z));
    m.text = s.text;
    out.markers.push_back(m);
  }
  return out;
}

// --- parameters -----------------------------------------------------------------------------------------

bool fromXmlRpc(const XmlRpc::XmlRpcValue& v, double& out) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return out = static_cast<double>(v), true;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return out = static_cast<int>(v), true;
  return false;
}
bool fromXmlRpc(const XmlRpc::XmlRpcValue& v, int& out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) return false;
  out = static_cast<int>(v);
  return true;
}
bool fromXmlRpc(const XmlRpc::XmlRpcValue& v, std::int64_t& out) {
  int i = 0;
  if (!fromXmlRpc(v, i)) return false;
  out = i;
  return true;
}
bool fromXmlRpc(const XmlRpc::XmlRpcValue& v, bool& out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) return false;
  out = static_cast<bool>(v);
  return true;
}
bool fromXmlRpc(const XmlRpc::XmlRpcValue& v, std::string& out) {
  // A track id written as a number in YAML (track_id: 7) is still an id.
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) return out = static_cast<std::string>(v), true;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return out = std::to_string(static_cast<int>(v)), true;
  return false;
}

/// Fills every setting not given on the command line from the node's private parameter of the same name.
/// Throws std::invalid_argument for a parameter of the wrong type.
void readParameters(const ros::NodeHandle& pnh, BridgeSettings& s,
                    const std::set<std::string>& explicit_keys) {
  std::set<std::string> known;
  for (auto& row : settingTable(s)) {
    const std::string key = row.key();
    known.insert(key);
    if (row.scope == Setting::Scope::Streams || row.scope == Setting::Scope::Ros2 ||
        explicit_keys.count(key) || !pnh.hasParam(key))
      continue;
    XmlRpc::XmlRpcValue v;
    pnh.getParam(key, v);
    std::visit(
        [&](auto* field) {
          using T = std::remove_pointer_t<decltype(field)>;
          if (!fromXmlRpc(v, *field)) {
            throw std::invalid_argument("parameter " + pnh.resolveName(key) + " must be " +
                                        settingTypeName<T>());
          }
        },
        row.value);
  }
  // A misspelt parameter would otherwise be silently ignored.
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  const std::string prefix = pnh.getNamespace() + "/";
  for (const auto& n : names) {
    if (n.rfind(prefix, 0) != 0) continue;
    const std::string key = n.substr(prefix.size());
    if (!known.count(key)) ROS_WARN("fa_bridge: unknown parameter %s (ignored)", n.c_str());
  }
}

// --- the node ---------------------------------------------------------------------------------------------

// tf2_ros's answer in TfBuffer's terms. tf2 throws one ExtrapolationException for both ways; a time before
// the newest the chain has is past its history (refused), a later one is not there yet (waited for).
TfLookup lookUpInRos(const tf2_ros::Buffer& tf, const std::string& target, const std::string& source,
                     std::optional<std::int64_t> time_ns) {
  TfLookup out;
  ros::Time at(0);
  if (time_ns) at.fromNSec(static_cast<std::uint64_t>(std::max<std::int64_t>(*time_ns, 0)));
  try {
    const geometry_msgs::TransformStamped t = tf.lookupTransform(target, source, at);
    const auto& v = t.transform.translation;
    const auto& q = t.transform.rotation;
    out.transform.translation = {v.x, v.y, v.z};
    out.transform.rotation = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
    out.stamp_ns = static_cast<std::int64_t>(t.header.stamp.toNSec());
  } catch (const tf2::ExtrapolationException& e) {
    ros::Time newest;
    try {
      newest = tf.lookupTransform(target, source, ros::Time(0)).header.stamp;
    } catch (const tf2::TransformException&) {
    }
    out.error = !newest.isZero() && at < newest ? TfError::ExtrapolationPast : TfError::ExtrapolationFuture;
    out.message = e.what();
  } catch (const tf2::ConnectivityException& e) {
    out.error = TfError::NotConnected;
    out.message = e.what();
  } catch (const tf2::TransformException& e) {
    out.error = TfError::UnknownFrame;
    out.message = e.what();
  }
  return out;
}

PersonMessage personMessage(const std_msgs::Header& header, const std::vector<geometry_msgs::Pose>& poses,
                            bool array) {
  PersonMessage m;
  m.stamp_ns = static_cast<std::int64_t>(header.stamp.toNSec());
  m.frame = header.frame_id;
  m.array = array;
  for (const geometry_msgs::Pose& p : poses)
    m.poses.push_back({p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y,
                       p.orientation.z, p.orientation.w});
  return m;
}

class RosNode {
 public:
  RosNode(BridgeSettings s, BridgeSetup setup, std::ostream& log)
      : s_(std::move(s)),
        setup_(std::move(setup)),
        core_(setup_.core),
        client_(setup_.client),
        log_(log),
        map_frame_(setup_.core.map_frame),
        tf_(ros::Duration(30.0)),
        listener_(tf_, nh_),
        inputs_(
            core_,
            [this](const std::string& target, const std::string& source,
                   std::optional<std::int64_t> time_ns) { return lookUpInRos(tf_, target, source, time_ns); },
            s_.ros.base_frame, s_.ros.transform_wait,
            [](const std::string& line) { ROS_WARN_THROTTLE(2.0, "fa_bridge: %s", line.c_str()); }) {}

  int run(const std::atomic<bool>& stop);

 private:
  void onOdom(const nav_msgs::OdometryConstPtr& m);
  void onPerson(PersonMessage msg);
  void onMap(const nav_msgs::OccupancyGridConstPtr& m);
  void onSelectTarget(const std_msgs::StringConstPtr& m);
  void onSelectPoint(const geometry_msgs::PointStampedConstPtr& m);
  void tick(double now);
  // Topic names starting with "~" are the node's private ones (NodeHandle methods refuse "~" names).
  ros::NodeHandle& handleFor(const std::string& topic) { return topic.rfind('~', 0) == 0 ? pnh_ : nh_; }
  static std::string bare(const std::string& topic) {
    if (topic.rfind("~/", 0) == 0) return topic.substr(2);
    return topic.rfind('~', 0) == 0 ? topic.substr(1) : topic;
  }
  template <class M>
  ros::Publisher advertise(const std::string& topic, int queue, bool latch = false) {
    return handleFor(topic).advertise<M>(bare(topic), queue, latch);
  }
  template <class M, class F>
  void subscribe(const std::string& topic, int queue, F&& callback) {
    if (topic.empty()) return;
    subs_.push_back(handleFor(topic).subscribe<M>(bare(topic), queue, std::forward<F>(callback)));
  }
  std::string resolved(const std::string& topic) {
    return topic.empty() ? std::string("(off)") : handleFor(topic).resolveName(bare(topic));
  }

  BridgeSettings s_;
  BridgeSetup setup_;
  BridgeCore core_;
  client::Client client_;
  std::ostream& log_;
  std::string map_frame_;
  ros::NodeHandle nh_;
  ros::NodeHandle pnh_{"~"};
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::mutex mutex_;  // guards core_ and inputs_; never held during an HTTP call
  TfInputs inputs_;
  ros::Publisher pub_goal_, pub_cancel_, pub_tree_, pub_people_, pub_state_;
  std::vector<ros::Subscriber> subs_;
  std::uint64_t answers_seen_ = 0;
};

void RosNode::onOdom(const nav_msgs::OdometryConstPtr& m) {
  const double now = ros::Time::now().toSec();
  std::lock_guard lock(mutex_);
  if (m->header.stamp.isZero()) {
    core_.refuseRobotPose("odometry without a stamp", "odometry with a zero stamp (stamps must be explicit)",
                          now);
    return;
  }
  OdomInput in{m->header.stamp.toSec(),
               {m->pose.pose.position.x, m->pose.pose.position.y, yawOf(m->pose.pose.orientation)},
               m->header.frame_id};
  const auto r = core_.addOdom(in, now);
  if (r.status == InputStatus::Refused)
    ROS_WARN_THROTTLE(2.0, "fa_bridge: odometry refused: %s", r.why.c_str());
}

void RosNode::onPerson(PersonMessage msg) {
  const double now = ros::Time::now().toSec();
  std::lock_guard lock(mutex_);
  inputs_.addPerson(std::move(msg), now);
}

void RosNode::onMap(const nav_msgs::OccupancyGridConstPtr& m) {
  MapInput in;
  in.frame = m->header.frame_id;
  in.stamp = m->header.stamp.toSec();
  in.load_time = m->info.map_load_time.toSec();
  auto& g = in.grid;
  g.resolution = m->info.resolution;
  g.width = static_cast<int>(std::min<std::uint32_t>(m->info.width, 1u << 30));
  g.height = static_cast<int>(std::min<std::uint32_t>(m->info.height, 1u << 30));
  g.origin = {m->info.origin.position.x, m->info.origin.position.y, yawOf(m->info.origin.orientation)};
  g.data = m->data;
  const double now = ros::Time::now().toSec();
  std::lock_guard lock(mutex_);
  const auto r = core_.addMap(std::move(in), now);
  if (r.status == InputStatus::Refused) {
    ROS_ERROR("fa_bridge: map refused: %s (%s)", r.reason.c_str(), r.why.c_str());
    log_ << "fa-bridge: map refused: " << r.reason << " (" << r.why << ")" << std::endl;
  } else if (r.status == InputStatus::Ignored) {
    ROS_INFO("fa_bridge: map on %s: %s", s_.ros.map_topic.c_str(), r.why.c_str());
    log_ << "fa-bridge: map: " << r.why << std::endl;
  } else {
    ROS_INFO("fa_bridge: new map on %s (%u x %u at %.3f m, map_load_time %.3f): uploading as '%s'",
             s_.ros.map_topic.c_str(), m->info.width, m->info.height, m->info.resolution,
             m->info.map_load_time.toSec(), core_.mapSync()->id().c_str());
    log_ << "fa-bridge: new map (" << m->info.width << " x " << m->info.height << "): uploading" << std::endl;
  }
}

void RosNode::onSelectTarget(const std_msgs::StringConstPtr& m) {
  std::lock_guard lock(mutex_);
  const auto r = core_.selectTarget(m->data, ros::Time::now().toSec());
  ROS_INFO("fa_bridge: %s", r.why.c_str());
}

void RosNode::onSelectPoint(const geometry_msgs::PointStampedConstPtr& m) {
  geometry_msgs::PointStamped p = *m;
  if (p.header.frame_id != map_frame_) {
    try {
      p = tf_.transform(p, map_frame_, ros::Duration(0.1));
    } catch (const tf2::TransformException& e) {
      ROS_WARN("fa_bridge: target point refused: no transform %s -> %s: %s", m->header.frame_id.c_str(),
               map_frame_.c_str(), e.what());
      return;
    }
  }
  std::lock_guard lock(mutex_);
  const auto r = core_.selectTargetNear(p.point.x, p.point.y, ros::Time::now().toSec());
  if (r.status == InputStatus::Refused) {
    ROS_WARN("fa_bridge: target point refused: %s", r.why.c_str());
  } else {
    ROS_INFO("fa_bridge: %s", r.why.c_str());
  }
}

void RosNode::tick(double now) {
  std::unique_lock lock(mutex_);
  inputs_.retryWaiting(now);
  if (s_.ros.robot_pose == "tf") inputs_.lookUpRobotPose(now);
  const std::uint64_t before = answers_seen_;
  PlanFunction plan = [&](const client::PlanRequest& r) {
    lock.unlock();
    client::CallOptions call;
    call.deadline = setup_.core.call_deadline;
    auto res = client_.plan(r, call);
    lock.lock();
    if (res) ++answers_seen_;
    return res;
  };
  PutMapFunction put = [&](const std::string& id, const client::OccupancyGridMap& g) {
    lock.unlock();
    client::CallOptions call;
    call.deadline = setup_.map_upload_timeout;
    auto res = client_.putMap(id, g, call);
    lock.lock();
    return res;
  };
  TickOutput out = core_.tick(
      now, plan, [] { return ros::Time::now().toSec(); }, put);
  std::optional<client::PlanAnswer> answer;
  if (answers_seen_ != before && core_.lastAnswer()) answer = *core_.lastAnswer();
  const ros::Time stamp(now);
  const double lifetime = s_.ros.marker_lifetime;
  pub_people_.publish(toMessage(peopleMarkers(core_), map_frame_, stamp, lifetime));
  lock.unlock();

  if (out.map_event) {
    ROS_INFO("fa_bridge: %s", out.map_event->c_str());
    log_ << "fa-bridge: " << *out.map_event << std::endl;
  }
  if (out.state) {
    std_msgs::String msg;
    msg.data = out.state->text();
    pub_state_.publish(msg);
    log_ << "fa-bridge: state: " << out.state->text() << (out.detail.empty() ? "" : " (" + out.detail + ")")
         << std::endl;
  }
  if (out.hold) {
    if (pub_cancel_) pub_cancel_.publish(actionlib_msgs::GoalID{});
    pub_tree_.publish(toMessage(deleteAllMarkers(), map_frame_, stamp, lifetime));  // a held robot: no plan
  }
  if (out.goal) {
    geometry_msgs::PoseStamped g;
    g.header.frame_id = out.goal->frame;
    g.header.stamp = ros::Time(out.goal->stamp);
    g.header.seq = static_cast<std::uint32_t>(out.goal->seq);
    g.pose.position = point(out.goal->pose.x, out.goal->pose.y, 0.0);
    g.pose.orientation = quaternionOf(out.goal->pose.theta);
    pub_goal_.publish(g);
  }
  if (answer && !out.hold) {
    pub_tree_.publish(toMessage(treeMarkers(*answer, setup_.core.options.robot_radius.value_or(0.3)),
                                map_frame_, stamp, lifetime));
  }
}

int RosNode::run(const std::atomic<bool>& stop) {
  const auto& r = s_.ros;
  pub_goal_ = advertise<geometry_msgs::PoseStamped>(r.goal_topic, 10);
  pub_tree_ = advertise<visualization_msgs::MarkerArray>(r.tree_topic, 2);
  pub_people_ = advertise<visualization_msgs::MarkerArray>(r.people_markers_topic, 2);
  pub_state_ = advertise<std_msgs::String>(r.state_topic, 10, /*latch=*/true);
  if (!r.cancel_topic.empty()) pub_cancel_ = advertise<actionlib_msgs::GoalID>(r.cancel_topic, 10);
  if (r.robot_pose == "odom") {
    subscribe<nav_msgs::Odometry>(r.odom_topic, 20,
                                  [this](const nav_msgs::OdometryConstPtr& m) { onOdom(m); });
  }
  subscribe<geometry_msgs::PoseStamped>(r.person_topic, 20,
                                        [this](const geometry_msgs::PoseStampedConstPtr& m) {
                                          onPerson(personMessage(m->header, {m->pose}, false));
                                        });
  subscribe<geometry_msgs::PoseArray>(r.people_topic, 20, [this](const geometry_msgs::PoseArrayConstPtr& m) {
    onPerson(personMessage(m->header, m->poses, true));
  });
  if (setup_.core.upload_map) {
    subscribe<nav_msgs::OccupancyGrid>(r.map_topic, 2,
                                       [this](const nav_msgs::OccupancyGridConstPtr& m) { onMap(m); });
  }
  subscribe<std_msgs::String>(r.select_target_topic, 5,
                              [this](const std_msgs::StringConstPtr& m) { onSelectTarget(m); });
  subscribe<geometry_msgs::PointStamped>(
      r.select_target_point_topic, 5,
      [this](const geometry_msgs::PointStampedConstPtr& m) { onSelectPoint(m); });
  {
    std_msgs::String msg;
    msg.data = core_.state().text();
    pub_state_.publish(msg);
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  log_ << "fa-bridge: ROS node " << ros::this_node::getName() << ": robot pose "
       << (r.robot_pose == "tf" ? "tf " + map_frame_ + " -> " + r.base_frame
                                : "odometry on " + resolved(r.odom_topic))
       << ", people on " << resolved(r.person_topic) << " + " << resolved(r.people_topic) << ", map "
       << (setup_.core.upload_map ? resolved(r.map_topic) + " uploaded as '" + *setup_.core.map_id + "'"
           : setup_.core.map_id   ? "'" + *setup_.core.map_id + "' on the service"
                                  : std::string("none (free space)"))
       << " -> goals on " << resolved(r.goal_topic) << ", state on " << resolved(r.state_topic)
       << ", tree on " << resolved(r.tree_topic) << ", server " << s_.server
       << (ros::Time::isSimTime() ? " (sim time)" : "") << std::endl;

  // The loop runs on ROS time: under /use_sim_time it follows /clock (a bag played faster or paused).
  const double period = setup_.core.period;
  bool waiting_for_clock_logged = false;
  double next = -1.0;
  double last_now = -1.0;
  while (ros::ok() && !stop.load()) {
    const ros::Time t = ros::Time::now();
    if (t.isZero()) {
      if (!waiting_for_clock_logged) log_ << "fa-bridge: waiting for /clock (use_sim_time)" << std::endl;
      waiting_for_clock_logged = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    const double now = t.toSec();
    if (last_now >= 0.0 && now < last_now - 1e-6) {
      // A bag played again: everything stamped is from another timeline (tf's listener clears its buffer
      // too).
      ROS_WARN("fa_bridge: ROS time jumped back from %.3f to %.3f: starting over", last_now, now);
      std::lock_guard lock(mutex_);
      core_.resetTime();
      inputs_.clear();
      next = -1.0;
    }
    last_now = now;
    if (next >= 0.0 && now < next) {
      {
        std::lock_guard lock(mutex_);
        inputs_.retryWaiting(now);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    next = next < 0.0 ? now + period : next + period;
    if (next <= now) next = now + period;  // fell behind (a slow call, a jump forward): no burst of ticks
    tick(now);
  }
  spinner.stop();
  ros::shutdown();
  return 0;
}

}  // namespace

int runRos(BridgeSettings settings, const std::set<std::string>& explicit_keys, int argc, char** argv,
           std::ostream& log, const std::atomic<bool>& stop) {
  ros::init(argc, argv, settings.ros.node_name);
  ros::NodeHandle pnh("~");
  try {
    readParameters(pnh, settings, explicit_keys);
    if (settings.upload_map && settings.map_id.empty())
      settings.map_id = mapIdFromNodeName(ros::this_node::getName());
    BridgeSetup setup = makeSetup(settings);
    if (settings.ros.robot_pose == "tf") {
      setup.core.robot_pose_name = "transform " + setup.core.map_frame + " -> " + settings.ros.base_frame;
    }
    RosNode node(std::move(settings), std::move(setup), log);
    return node.run(stop);
  } catch (const std::invalid_argument& e) {
    log << "fa-bridge: " << e.what() << std::endl;
    ROS_FATAL("fa_bridge: %s", e.what());
    ros::shutdown();
    return 2;
  }
}

}  // namespace followahead::bridge
