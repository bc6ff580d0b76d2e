#pragma once

// The goal the ROS tests expect: fa-server asked directly with the poses a bridge should have sent (C++17:
// the ROS 1 test includes it).
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "followahead/client/client.hpp"
#include "pose2.hpp"

namespace fa_test {

/// A standing person (any history length gives the same prediction) and the robot at `robot` (map frame), on
/// `map_id` (unset: free space), with the bridges' ROS options (the full tree, `expansions`).
inline followahead::client::Pose expectedGoal(const std::string& server_url,
                                              const std::optional<std::string>& map_id, const Pose2& robot,
                                              const Pose2& person, int expansions) {
  namespace fc = followahead::client;
  fc::ClientConfig c;
  c.base_url = server_url;
  fc::Client client(c);
  fc::PlanRequest r;
  r.robot = {robot.x, robot.y, robot.yaw};
  r.history = {{100.0, person.x, person.y, person.yaw}, {100.5, person.x, person.y, person.yaw}};
  r.map_id = map_id;
  r.options.expansions = expansions;
  r.options.tree = "full";
  auto a = client.plan(r);
  EXPECT_TRUE(a) << a.error().message();
  EXPECT_TRUE(a->ok) << a->reason;
  return a->goal.value_or(fc::Pose{});
}

}  // namespace fa_test
