#include "followahead/bridge/ros_adapter.hpp"

#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <unordered_map>

#include <actionlib_msgs/GoalID.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "followahead/bridge/stream_adapters.hpp"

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

visualization_msgs::Marker marker(const std::string& frame, const ros::Time& stamp, const std::string& ns, int type,
                                  const std_msgs::ColorRGBA& c) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = 0;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = 0.02;
  m.color = c;
  return m;
}

}  // namespace

/// The search tree as the paper's Fig. 1: edges to collision children red, to occluded children blue, the rest
/// grey; the chosen path and the goal green; the person's prediction yellow.
visualization_msgs::MarkerArray treeMarkers(const client::PlanAnswer& a, const std::string& frame,
                                            const ros::Time& stamp) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);

  auto ok = marker(frame, stamp, "edges_ok", visualization_msgs::Marker::LINE_LIST, colour(0.6f, 0.6f, 0.6f, 0.6f));
  auto collision = marker(frame, stamp, "edges_collision", visualization_msgs::Marker::LINE_LIST, colour(1, 0, 0));
  auto occluded = marker(frame, stamp, "edges_occluded", visualization_msgs::Marker::LINE_LIST, colour(0, 0, 1));
  std::unordered_map<int, const client::TreeNode*> by_id;
  for (const auto& n : a.tree) by_id[n.id] = &n;
  for (const auto& n : a.tree) {
    auto parent = by_id.find(n.parent);
    if (parent == by_id.end()) continue;
    auto& m = n.status == client::NodeStatus::Collision  ? collision
              : n.status == client::NodeStatus::Occluded ? occluded
                                                         : ok;
    m.points.push_back(point(parent->second->robot.x, parent->second->robot.y));
    m.points.push_back(point(n.robot.x, n.robot.y));
  }
  for (auto* m : {&ok, &collision, &occluded}) {
    if (!m->points.empty()) out.markers.push_back(*m);
  }
  if (a.path.size() >= 2) {
    auto path = marker(frame, stamp, "path", visualization_msgs::Marker::LINE_STRIP, colour(0, 0.8f, 0));
    path.scale.x = 0.04;
    for (const auto& p : a.path) path.points.push_back(point(p.x, p.y, 0.06));
    out.markers.push_back(path);
  }
  if (a.human_prediction.size() >= 2) {
    auto pred = marker(frame, stamp, "human_prediction", visualization_msgs::Marker::LINE_STRIP, colour(1, 0.8f, 0));
    pred.scale.x = 0.03;
    for (const auto& p : a.human_prediction) pred.points.push_back(point(p.x, p.y, 0.06));
    out.markers.push_back(pred);
  }
  if (a.goal) {
    auto goal = marker(frame, stamp, "goal", visualization_msgs::Marker::ARROW, colour(0, 1, 0));
    goal.pose.position = point(a.goal->x, a.goal->y, 0.1);
    goal.pose.orientation = quaternionOf(a.goal->theta);
    goal.scale.x = 0.4;
    goal.scale.y = 0.08;
    goal.scale.z = 0.08;
    out.markers.push_back(goal);
  }
  return out;
}

int runRos(BridgeCore& core, client::Client& client, RosOptions o, int argc, char** argv, std::ostream& log,
           const std::atomic<bool>& stop) {
  ros::init(argc, argv, o.node_name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  pnh.param("odom_topic", o.odom_topic, o.odom_topic);
  pnh.param("person_topic", o.person_topic, o.person_topic);
  pnh.param("goal_topic", o.goal_topic, o.goal_topic);
  pnh.param("cancel_topic", o.cancel_topic, o.cancel_topic);
  pnh.param("markers_topic", o.markers_topic, o.markers_topic);
  pnh.param("state_topic", o.state_topic, o.state_topic);
  const std::string frame = core.config().map_frame;

  std::mutex mutex;  // guards core; never held during the HTTP call
  auto pub_goal = nh.advertise<geometry_msgs::PoseStamped>(o.goal_topic, 10);
  auto pub_markers = nh.advertise<visualization_msgs::MarkerArray>(o.markers_topic, 2);
  auto pub_state = nh.advertise<std_msgs::String>(o.state_topic, 10, /*latch=*/true);
  ros::Publisher pub_cancel;
  if (!o.cancel_topic.empty()) pub_cancel = nh.advertise<actionlib_msgs::GoalID>(o.cancel_topic, 10);

  auto report = [&](const InputResult& r, const char* what) {
    if (r.status == InputStatus::Refused) ROS_WARN_THROTTLE(2.0, "fa_bridge: %s refused: %s", what, r.why.c_str());
  };
  auto odom_sub = nh.subscribe<nav_msgs::Odometry>(o.odom_topic, 20, [&](const nav_msgs::OdometryConstPtr& m) {
    if (m->header.stamp.isZero()) {
      ROS_WARN_THROTTLE(2.0, "fa_bridge: odometry with a zero stamp refused (stamps must be explicit)");
      return;
    }
    OdomInput in{m->header.stamp.toSec(), {m->pose.pose.position.x, m->pose.pose.position.y,
                                           yawOf(m->pose.pose.orientation)}, m->header.frame_id};
    std::lock_guard lock(mutex);
    report(core.addOdom(in, ros::Time::now().toSec()), "odometry");
  });
  auto person_sub =
      nh.subscribe<geometry_msgs::PoseStamped>(o.person_topic, 20, [&](const geometry_msgs::PoseStampedConstPtr& m) {
        if (m->header.stamp.isZero()) {
          ROS_WARN_THROTTLE(2.0, "fa_bridge: person pose with a zero stamp refused (stamps must be explicit)");
          return;
        }
        const auto& q = m->pose.orientation;
        PersonInput in;
        in.stamp = m->header.stamp.toSec();
        in.x = m->pose.position.x;
        in.y = m->pose.position.y;
        // An all-zero quaternion is how many trackers say "no heading".
        if (q.x != 0.0 || q.y != 0.0 || q.z != 0.0 || q.w != 0.0) in.theta = yawOf(q);
        in.frame = m->header.frame_id;
        std::lock_guard lock(mutex);
        report(core.addPerson(in, ros::Time::now().toSec()), "person pose");
      });

  auto publishState = [&](const State& s) {
    std_msgs::String msg;
    msg.data = s.text();
    pub_state.publish(msg);
  };
  publishState(core.state());
  ros::AsyncSpinner spinner(1);
  spinner.start();
  log << "fa-bridge: ROS node " << ros::this_node::getName() << ": " << o.odom_topic << " + " << o.person_topic
      << " -> " << o.goal_topic << ", tree on " << o.markers_topic << std::endl;

  const double period = core.config().period;
  const double deadline = core.config().call_deadline;
  auto next = std::chrono::steady_clock::now();
  std::uint64_t answers_seen = 0;
  while (ros::ok() && !stop.load()) {
    std::this_thread::sleep_until(next);
    next += std::chrono::microseconds(static_cast<std::int64_t>(period * 1e6));
    std::unique_lock lock(mutex);
    PlanFunction plan = [&](const client::PlanRequest& r) {
      lock.unlock();
      client::CallOptions call;
      call.deadline = deadline;
      auto res = client.plan(r, call);
      lock.lock();
      if (res) ++answers_seen;
      return res;
    };
    const std::uint64_t before = answers_seen;
    const double now = ros::Time::now().toSec();
    TickOutput out = core.tick(now, plan, [] { return ros::Time::now().toSec(); });
    std::optional<client::PlanAnswer> answer;
    if (answers_seen != before && core.lastAnswer()) answer = *core.lastAnswer();
    lock.unlock();

    if (out.state) {
      publishState(*out.state);
      log << "fa-bridge: state: " << out.state->text() << (out.detail.empty() ? "" : " (" + out.detail + ")")
          << std::endl;
    }
    if (out.hold && pub_cancel) pub_cancel.publish(actionlib_msgs::GoalID{});
    if (out.goal) {
      geometry_msgs::PoseStamped g;
      g.header.frame_id = out.goal->frame;
      g.header.stamp = ros::Time(out.goal->stamp);
      g.header.seq = static_cast<std::uint32_t>(out.goal->seq);
      g.pose.position = point(out.goal->pose.x, out.goal->pose.y, 0.0);
      g.pose.orientation = quaternionOf(out.goal->pose.theta);
      pub_goal.publish(g);
    }
    if (answer) pub_markers.publish(treeMarkers(*answer, frame, ros::Time(now)));
  }
  spinner.stop();
  ros::shutdown();
  return 0;
}

}  // namespace followahead::bridge
