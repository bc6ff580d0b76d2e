#pragma once

// Small fixtures the planner tests share: a walking person's history, a hand-made Q-net, synthetic grids.

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include "followahead/mcts.hpp"
#include "followahead/occupancy_grid.hpp"
#include "followahead/qnet.hpp"

namespace followahead {

constexpr double kPi = std::numbers::pi;

// The person walks from (x0, y0) along `heading` at `speed` m/s; samples every 0.25 s for 2 s, newest at t
// = 2.
inline std::vector<HumanSample> walk(double x0, double y0, double heading, double speed) {
  std::vector<HumanSample> h;
  for (int i = 0; i <= 8; ++i) {
    const double t = 0.25 * i;
    h.push_back({t, x0 + speed * t * std::cos(heading), y0 + speed * t * std::sin(heading), std::nullopt});
  }
  return h;
}

// A hand-made Q-net (observation [x, y, cos, sin] of the person in the robot frame): it steers toward the
// point 1.5 m ahead of the person. y_t = y + 1.5 sin is that point's lateral offset; hidden relu(y_t),
// relu(-y_t); Q(right) = 0.5 (relu(-y_t) - relu(y_t)), Q(straight) = 0.5 - 0.5 |y_t|, Q(left) = -Q(right).
inline std::shared_ptr<const QNet> steeringNet() {
  QNetWeights w;
  w.observation = ObservationKind::RobotFramePoseSinCos;
  w.action_turns = {-kPi / 4, 0.0, kPi / 4};
  DenseLayer hidden;
  hidden.weight.resize(2, 4);
  hidden.weight << 0, 1, 0, 1.5,  //
      0, -1, 0, -1.5;
  hidden.bias = Eigen::VectorXf::Zero(2);
  hidden.activation = Activation::Relu;
  DenseLayer out;
  out.weight.resize(3, 2);
  out.weight << -0.5, 0.5,  //
      -0.5, -0.5,           //
      0.5, -0.5;
  out.bias = Eigen::VectorXf::Zero(3);
  out.bias(1) = 0.5f;
  w.layers = {hidden, out};
  return std::make_shared<const QNet>(w);
}

// A grid of `w` x `h` metres at 5 cm, origin (x0, y0), all free; `box` marks rectangles occupied.
struct GridBuilder {
  GridInfo info;
  std::vector<CellState> cells;
  GridBuilder(double w, double h, double x0, double y0) {
    info.resolution = 0.05;
    info.width = static_cast<int>(std::lround(w / 0.05));
    info.height = static_cast<int>(std::lround(h / 0.05));
    info.origin = {x0, y0, 0.0};
    cells.assign(static_cast<std::size_t>(info.width * info.height), CellState::Free);
  }
  GridBuilder& box(double x_min, double y_min, double x_max, double y_max,
                   CellState s = CellState::Occupied) {
    for (int cy = 0; cy < info.height; ++cy) {
      for (int cx = 0; cx < info.width; ++cx) {
        const double x = info.origin.x + (cx + 0.5) * 0.05, y = info.origin.y + (cy + 0.5) * 0.05;
        if (x >= x_min && x <= x_max && y >= y_min && y <= y_max) {
          cells[static_cast<std::size_t>(cy * info.width + cx)] = s;
        }
      }
    }
    return *this;
  }
  OccupancyGrid build() const { return OccupancyGrid(info, cells); }
};

inline StopCondition budget(int expansions,
                            std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt,
                            const std::atomic<bool>* cancel = nullptr) {
  StopCondition stop;
  stop.max_expansions = expansions;
  stop.deadline = deadline;
  stop.cancel = cancel;
  return stop;
}

// Lead as the closed-loop suite has it plan: the suite's footprint and margin.
inline SearchConfig leadConfig() {
  SearchConfig c = SearchConfig::lead();
  c.robot_radius = 0.25;
  c.safety_margin = 0.15;
  return c;
}

inline PlanRequest walkRequest(Pose2D robot, double px = 0.0, double py = 0.0, double heading = 0.0,
                               double speed = 0.6) {
  PlanRequest req;
  req.robot = robot;
  req.history =
      walk(px - 2.0 * speed * std::cos(heading), py - 2.0 * speed * std::sin(heading), heading, speed);
  return req;
}

}  // namespace followahead
