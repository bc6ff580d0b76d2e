#include "followahead/bridge/markers.hpp"

#include <unordered_map>

namespace followahead::bridge {
namespace {

MarkerSpec marker(const std::string& ns, int type, MarkerColour c, int id = 0) {
  MarkerSpec m;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.colour = c;
  return m;
}

MarkerPoint at(double x, double y, double z = 0.05) { return {x, y, z}; }

}  // namespace

std::vector<MarkerSpec> deleteAllMarkers() {
  MarkerSpec clear;
  clear.action = MarkerSpec::DeleteAll;
  return {clear};
}

std::vector<MarkerSpec> treeMarkers(const client::PlanAnswer& a, double robot_radius) {
  std::vector<MarkerSpec> out = deleteAllMarkers();
  auto ok = marker("edges_ok", MarkerSpec::LineList, {0.6f, 0.6f, 0.6f, 0.6f});
  auto collision = marker("edges_collision", MarkerSpec::LineList, {1, 0, 0, 1});
  auto occluded = marker("edges_occluded", MarkerSpec::LineList, {0, 0, 1, 1});
  std::unordered_map<int, const client::TreeNode*> by_id;
  for (const auto& n : a.tree) by_id[n.id] = &n;
  for (const auto& n : a.tree) {
    auto parent = by_id.find(n.parent);
    if (parent == by_id.end()) continue;
    auto& m = n.status == client::NodeStatus::Collision  ? collision
              : n.status == client::NodeStatus::Occluded ? occluded
                                                         : ok;
    m.points.push_back(at(parent->second->robot.x, parent->second->robot.y));
    m.points.push_back(at(n.robot.x, n.robot.y));
  }
  for (auto* m : {&ok, &collision, &occluded}) {
    if (!m->points.empty()) out.push_back(*m);
  }
  if (!a.path.empty()) {
    auto robot = marker("robot", MarkerSpec::Cylinder, {0.2f, 0.4f, 1.0f, 0.5f});
    robot.position = at(a.path.front().x, a.path.front().y, 0.01);
    robot.scale = {2.0 * robot_radius, 2.0 * robot_radius, 0.02};
    out.push_back(robot);
  }
  if (a.path.size() >= 2) {
    auto path = marker("path", MarkerSpec::LineStrip, {0, 0.8f, 0, 1});
    path.scale.x = 0.04;
    for (const auto& p : a.path) path.points.push_back(at(p.x, p.y, 0.06));
    out.push_back(path);
  }
  if (a.human_prediction.size() >= 2) {
    auto pred = marker("human_prediction", MarkerSpec::LineStrip, {1, 0.8f, 0, 1});
    pred.scale.x = 0.03;
    for (const auto& p : a.human_prediction) pred.points.push_back(at(p.x, p.y, 0.06));
    out.push_back(pred);
  }
  if (a.goal) {
    auto goal = marker("goal", MarkerSpec::Arrow, {0, 1, 0, 1});
    goal.position = at(a.goal->x, a.goal->y, 0.1);
    goal.yaw = a.goal->theta;
    goal.scale = {0.4, 0.08, 0.08};
    out.push_back(goal);
  }
  return out;
}

std::vector<MarkerSpec> peopleMarkers(const BridgeCore& core) {
  std::vector<MarkerSpec> out = deleteAllMarkers();
  int id = 0;
  auto add = [&](const client::HumanSample& s, const std::string& label, MarkerColour c) {
    auto body = marker("people", MarkerSpec::Cylinder, c, id++);
    body.position = at(s.x, s.y, 0.85);
    body.scale = {0.35, 0.35, 1.7};
    out.push_back(body);
    auto text = marker("labels", MarkerSpec::TextViewFacing, {1, 1, 1, 1}, id++);
    text.position = at(s.x, s.y, 1.95);
    text.scale = {0.02, 0.0, 0.25};
    text.text = label;
    out.push_back(text);
  };
  if (auto followed = core.followedPerson(); followed && core.state().mode != Mode::Waiting) {
    const auto track = core.lockedTrack().value_or("");
    add(*followed, track.empty() ? "followed" : "followed (" + track + ")", {0.1f, 0.9f, 0.2f, 0.6f});
  }
  for (const auto& o : core.others()) add(o.last, o.id.empty() ? "person" : o.id, {0.6f, 0.6f, 0.6f, 0.5f});
  return out;
}

}  // namespace followahead::bridge
