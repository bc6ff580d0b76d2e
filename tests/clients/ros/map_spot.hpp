#pragma once

#include <string>

// Map queries for the ROS test, in their own C++20 file: ROS 1's message headers need C++17
// (std::allocator<void>::rebind is gone in C++20), the planner headers need C++20.
namespace fa_test {

struct Spot {
  double x = 0, y = 0, theta = 0;
};

/// A robot pose with 0.4 m of clearance, room 1.2 m behind it for the person, and an obstacle 0.9-1.8 m
/// ahead.
Spot spotNearAWall(const std::string& map_yaml);
/// Distance to the nearest obstacle (m) at (x, y) in that map.
double clearanceAt(const std::string& map_yaml, double x, double y);

}  // namespace fa_test
