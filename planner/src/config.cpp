#include "followahead/config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace followahead {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) {
    throw std::invalid_argument(std::string("SearchConfig.") + field + ": " + what);
  }
}

}  // namespace

void SearchConfig::validate() const {
  require(method == SearchMethod::MctsDrl || method == SearchMethod::Mcts || method == SearchMethod::Drl ||
              method == SearchMethod::Lead,
          "method", "unknown method");
  // depth is stored in a uint8_t per node.
  require(max_depth >= 1 && max_depth <= 255, "max_depth", "must be in [1, 255]");
  require(std::isfinite(exploration) && exploration >= 0.0, "exploration", "must be finite and >= 0");
  require(std::isfinite(time_step) && time_step > 0.0, "time_step", "must be finite and > 0");
  require(std::isfinite(step_length) && step_length > 0.0, "step_length", "must be finite and > 0");
  // action is stored in an int8_t per node.
  require(!action_turns.empty() && action_turns.size() <= 127, "action_turns", "needs 1 to 127 actions");
  for (double turn : action_turns) {
    require(std::isfinite(turn), "action_turns", "must be finite");
  }
  require(std::isfinite(robot_radius) && robot_radius >= 0.0, "robot_radius", "must be finite and >= 0");
  require(std::isfinite(safety_margin) && safety_margin >= 0.0, "safety_margin", "must be finite and >= 0");
  require(std::isfinite(rollout_discount) && rollout_discount > 0.0 && rollout_discount <= 1.0,
          "rollout_discount", "must be in (0, 1]");
  require(predictor == PredictorKind::Linear || predictor == PredictorKind::Ctrv ||
              predictor == PredictorKind::Cv,
          "predictor", "unknown kind");
  require(std::isfinite(max_speed) && max_speed > 0.0 && max_speed <= 10.0, "max_speed",
          "must be in (0, 10]");
  require(std::isfinite(max_turn_rate) && max_turn_rate > 0.0, "max_turn_rate", "must be finite and > 0");
  require(std::isfinite(acceleration) && acceleration > 0.0, "acceleration", "must be finite and > 0");
  require(std::isfinite(lead_distance) && lead_distance >= 0.0 && lead_distance <= 10.0, "lead_distance",
          "must be in [0, 10]");
  require(std::isfinite(discount) && discount > 0.0 && discount <= 1.0, "discount", "must be in (0, 1]");
  require(leaf == LeafValue::Net || leaf == LeafValue::Zero || leaf == LeafValue::Rollout, "leaf",
          "unknown leaf value");
  require(std::isfinite(person_spread) && person_spread >= 0.0 && person_spread <= 5.0, "person_spread",
          "must be in [0, 5] m");
  require(std::isfinite(person_spread_rate) && person_spread_rate >= 0.0 && person_spread_rate <= 5.0,
          "person_spread_rate", "must be in [0, 5] m/s");
  require(std::isfinite(reward_floor) && reward_floor >= -4.0 && reward_floor <= -1.0, "reward_floor",
          "must be in [-4, -1] (eq. 1 spans [-4, 2]; -1 is eq. 1's own floor)");
  require(std::isfinite(person_clearance) && person_clearance >= 0.0, "person_clearance",
          "must be finite and >= 0");
  require(std::isfinite(person_radius) && person_radius >= 0.0 && person_radius <= 1.0, "person_radius",
          "must be in [0, 1] m");
  require(std::isfinite(person_margin_cost) && person_margin_cost >= 1.0 && person_margin_cost <= 1000.0,
          "person_margin_cost", "must be in [1, 1000]");
  require(std::isfinite(heading_hold) && heading_hold >= 0.0 && heading_hold <= 3.15, "heading_hold",
          "must be in [0, 3.15] rad");
  require(std::isfinite(leaf_near_obstacles) && leaf_near_obstacles >= 0.0 && leaf_near_obstacles <= 1.0,
          "leaf_near_obstacles", "must be in [0, 1]");
  require(std::isfinite(occlusion_penalty) && occlusion_penalty >= 0.0 && occlusion_penalty <= 4.0,
          "occlusion_penalty", "must be in [0, 4]");
  require(std::isfinite(sight.sensor_height) && sight.sensor_height >= 0.0, "sight.sensor_height",
          "must be finite and >= 0");
  require(std::isfinite(sight.person_height) && sight.person_height >= 0.0, "sight.person_height",
          "must be finite and >= 0");
  require(std::isfinite(sight.person_radius) && sight.person_radius >= 0.0, "sight.person_radius",
          "must be finite and >= 0");
}

const char* toString(SearchMethod method) {
  switch (method) {
    case SearchMethod::MctsDrl:
      return "mcts_drl";
    case SearchMethod::Mcts:
      return "mcts";
    case SearchMethod::Drl:
      return "drl";
    case SearchMethod::Lead:
      return "lead";
  }
  return "unknown";
}

bool parseSearchMethod(const std::string& text, SearchMethod& out) {
  if (text == "mcts_drl") {
    out = SearchMethod::MctsDrl;
  } else if (text == "mcts") {
    out = SearchMethod::Mcts;
  } else if (text == "drl") {
    out = SearchMethod::Drl;
  } else if (text == "lead") {
    out = SearchMethod::Lead;
  } else {
    return false;
  }
  return true;
}

const char* toString(PredictorKind kind) {
  switch (kind) {
    case PredictorKind::Linear:
      return "linear";
    case PredictorKind::Ctrv:
      return "ctrv";
    case PredictorKind::Cv:
      return "cv";
  }
  return "unknown";
}

bool parsePredictorKind(const std::string& text, PredictorKind& out) {
  if (text == "linear") {
    out = PredictorKind::Linear;
  } else if (text == "ctrv") {
    out = PredictorKind::Ctrv;
  } else if (text == "cv") {
    out = PredictorKind::Cv;
  } else {
    return false;
  }
  return true;
}

const char* toString(LeafValue leaf) {
  switch (leaf) {
    case LeafValue::Net:
      return "net";
    case LeafValue::Zero:
      return "zero";
    case LeafValue::Rollout:
      return "rollout";
  }
  return "unknown";
}

bool parseLeafValue(const std::string& text, LeafValue& out) {
  if (text == "net") {
    out = LeafValue::Net;
  } else if (text == "zero") {
    out = LeafValue::Zero;
  } else if (text == "rollout") {
    out = LeafValue::Rollout;
  } else {
    return false;
  }
  return true;
}

}  // namespace followahead
