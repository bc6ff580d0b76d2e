#pragma once

#include <string>
#include <vector>

#include "followahead/bridge/bridge_core.hpp"

// What fa-bridge draws for rviz, as plain data: each ROS adapter turns these into its
// visualization_msgs/Marker type and adds the frame (the map frame), the stamp and the lifetime. C++17-clean
// (the ROS 1 adapter includes it).
namespace followahead::bridge {

struct MarkerPoint {
  double x = 0.0, y = 0.0, z = 0.0;
};

struct MarkerColour {
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

/// One visualization_msgs/Marker: the numbers are the message's (type and action codes included).
struct MarkerSpec {
  enum Type { Arrow = 0, Cylinder = 3, LineStrip = 4, LineList = 5, TextViewFacing = 9 };
  enum Action { Add = 0, DeleteAll = 3 };
  std::string ns;
  int id = 0;
  int type = Arrow;
  int action = Add;
  MarkerPoint position;  ///< pose.position, map frame (m)
  double yaw = 0.0;      ///< pose.orientation, about z (rad)
  MarkerPoint scale{0.02, 0.0, 0.0};
  MarkerColour colour;
  std::vector<MarkerPoint> points;
  std::string text;
};

/// A DELETEALL: rviz drops every marker of the topic (a held robot has no plan to show).
std::vector<MarkerSpec> deleteAllMarkers();

/// The search tree as the paper's Fig. 1, after a DELETEALL: edges to collision children red, to occluded
/// children blue, the rest grey; the chosen path and the goal green; the person's prediction yellow; the
/// robot's footprint (`robot_radius`, m) blue.
std::vector<MarkerSpec> treeMarkers(const client::PlanAnswer& answer, double robot_radius);

/// Who is followed, after a DELETEALL: a green column and label for the followed person, grey ones for the
/// others in view.
std::vector<MarkerSpec> peopleMarkers(const BridgeCore& core);

}  // namespace followahead::bridge
