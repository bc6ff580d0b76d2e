#include "followahead/mcts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "followahead/map_prediction.hpp"
#include "followahead/reward.hpp"
#include "lead.hpp"

namespace followahead {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::NoGoal:
      return "no_goal";
    case PlanStatus::InvalidRequest:
      return "invalid_request";
  }
  return "unknown";
}

namespace {

// Large enough for any real-time query, small enough that the reserved pool (about 80 bytes a node) stays
// in the tens of megabytes.
constexpr int kMaxExpansions = 100000;

// Other people in the tree methods' PeopleWorld: the room a disc leaves round the robot's footprint (so that
// the first moves away from them are free), and the smallest body worth planning round.
constexpr double kPersonStartGap = 0.25;   // m
constexpr double kMinPersonRadius = 0.05;  // m

bool finitePose(const Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

Pose2D toPose(const TimedPose& p) { return {p.x, p.y, wrapAngle(p.theta)}; }

// Poses of the person's prediction the method reads: the tree's depths, and for Lead 3 s more (its formation
// "ahead along the path" and its leaf rollouts look beyond the horizon).
int predictionSteps(const SearchConfig& config) {
  if (config.method != SearchMethod::Lead) return config.max_depth;
  return config.max_depth + static_cast<int>(std::ceil(3.0 / config.time_step - 1e-9));
}

// Nodes of the complete tree of `depth` levels below the root with `branching` children each, saturated at
// `cap`.
std::size_t fullTreeSize(std::size_t branching, int depth, std::size_t cap) {
  std::size_t total = 1;
  std::size_t level = 1;
  for (int d = 0; d < depth; ++d) {
    if (level > cap / branching) {
      return cap;
    }
    level *= branching;
    total += level;
    if (total >= cap) {
      return cap;
    }
  }
  return total;
}

// One plan's mutable state. Lives on the stack of Planner::plan; every buffer it touches is owned by the
// Planner or the PlanResult and reused across calls.
class Search {
 public:
  Search(const World& world, const SearchConfig& config, const QNet* qnet, QNet::Workspace& ws,
         std::vector<std::int32_t>& frontier, std::vector<float>& frontier_key,
         std::vector<std::int32_t>& slot, int max_expansions, PlanResult& out)
      : max_expansions_(max_expansions),
        world_(world),
        config_(config),
        qnet_(qnet),
        ws_(ws),
        frontier_(frontier),
        frontier_key_(frontier_key),
        slot_(slot),
        out_(out),
        tree_(out.tree),
        actions_(config.action_turns.size()),
        radius_(config.robot_radius + config.safety_margin),
        rng_(config.seed) {}

  void run(const StopCondition& stop) {
    if (config_.method == SearchMethod::Drl) {
      runGreedy(stop);
    } else {
      runTree(stop);
    }
  }

 private:
  bool moveClear(const Pose2D& from, const Pose2D& to) const {
    return world_.moveClear({from.x, from.y}, {to.x, to.y}, radius_, config_.robot_radius);
  }

  Pose2D humanAt(int depth) const {
    const auto& pred = out_.human_prediction;
    return toPose(pred[std::min(static_cast<std::size_t>(depth), pred.size() - 1)]);
  }

  bool stopNow(const StopCondition& stop) {
    if (stop.cancel != nullptr && stop.cancel->load(std::memory_order_relaxed)) {
      out_.stats.cancelled = true;
      return true;
    }
    if (stop.deadline && std::chrono::steady_clock::now() >= *stop.deadline) {
      out_.stats.stopped_by_deadline = true;
      return true;
    }
    return false;
  }

  // Discounted eq.-1 rewards of a uniformly random walk from the child at `depth` down to max_depth. The
  // child itself scores the first term, in phase with the person's predicted pose at its depth; a colliding
  // step scores -1 and ends the walk.
  double rollout(const Pose2D& start, int depth) {
    Pose2D robot = start;
    double discount = 1.0;
    double sum = followAheadReward(robot, humanAt(depth));
    for (int d = depth + 1; d <= config_.max_depth; ++d) {
      discount *= config_.rollout_discount;
      const std::size_t a = static_cast<std::size_t>(rng_() % actions_);
      const Pose2D next = applyStep(robot, config_.action_turns[a], config_.step_length);
      if (!moveClear(robot, next)) {
        sum -= discount;
        break;
      }
      robot = next;
      sum += discount * followAheadReward(robot, humanAt(d));
    }
    return sum;
  }

  // Creates all children of `parent` contiguously, checks and values them, and backpropagates. `q` receives
  // the Q values of the parent's observation when the method uses the net.
  void expand(std::int32_t parent, float* q) {
    const Node p = tree_[static_cast<std::size_t>(parent)];
    const int depth = p.depth + 1;
    const Pose2D human = humanAt(depth);
    if (qnet_ != nullptr) {
      // One net evaluation per expansion: Q(o_parent, .) values every child at once.
      qnet_->evaluateOne(p.robot, p.human, q, ws_);
    }
    const auto first = static_cast<std::int32_t>(tree_.size());
    double value_sum = 0.0;
    std::uint32_t valued = 0;
    for (std::size_t a = 0; a < actions_; ++a) {
      Node child;
      child.robot = applyStep(p.robot, config_.action_turns[a], config_.step_length);
      child.human = human;
      child.parent = parent;
      child.action = static_cast<std::int8_t>(a);
      child.depth = static_cast<std::uint8_t>(depth);
      if (!moveClear(p.robot, child.robot)) {
        child.status = NodeStatus::Collision;
        ++out_.stats.collisions;
      } else {
        if (!world_.lineOfSight(child.robot, child.human, config_.sight)) {
          child.status = NodeStatus::Occluded;
          child.own_value = -1.0;
          ++out_.stats.occlusions;
        } else if (qnet_ != nullptr) {
          child.own_value = static_cast<double>(q[a]);
        } else {
          child.own_value = rollout(child.robot, depth);
        }
        child.visits = 1;
        child.value = child.own_value;
        value_sum += child.own_value;
        ++valued;
      }
      tree_.add(child);
    }
    Node& pn = tree_[static_cast<std::size_t>(parent)];
    pn.first_child = first;
    pn.child_count = static_cast<std::uint8_t>(actions_);
    pn.expanded = true;
    ++out_.stats.expansions;
    // Every valued child adds one visit and its value to each ancestor: summed, one walk up suffices.
    for (std::int32_t i = parent; i >= 0; i = tree_[static_cast<std::size_t>(i)].parent) {
      Node& n = tree_[static_cast<std::size_t>(i)];
      n.visits += valued;
      n.value += value_sum;
    }
  }

  // The unexpanded Ok child of `parent` below max_depth with the highest own value (lowest index on ties),
  // or -1. Frontier leaves all have one visit, so among siblings this is also the highest UCB.
  std::int32_t bestFrontierChild(std::int32_t parent) const {
    const Node& p = tree_[static_cast<std::size_t>(parent)];
    if (p.depth + 1 >= config_.max_depth) {
      return -1;
    }
    std::int32_t best = -1;
    for (std::int32_t c = p.first_child; c < p.first_child + p.child_count; ++c) {
      const Node& n = tree_[static_cast<std::size_t>(c)];
      if (n.status == NodeStatus::Ok && !n.expanded &&
          (best < 0 || n.own_value > tree_[static_cast<std::size_t>(best)].own_value)) {
        best = c;
      }
    }
    return best;
  }

  // Eq. 4 for a frontier leaf (one visit, value = own value) under a parent with `parent_visits`.
  float leafUcb(std::int32_t child, std::uint32_t parent_visits) const {
    const double own = tree_[static_cast<std::size_t>(child)].own_value;
    return static_cast<float>(own +
                              config_.exploration * std::sqrt(std::log(static_cast<double>(parent_visits))));
  }

  // The frontier is kept per parent: slot_[node] indexes frontier_ / frontier_key_, which hold that parent's
  // best frontier child and its UCB. Only the ancestors of an expanded node change visits, so only their keys
  // are refreshed; selection is a scan of the contiguous key array.
  void setSlot(std::int32_t parent) {
    const std::int32_t best = bestFrontierChild(parent);
    std::int32_t& s = slot_[static_cast<std::size_t>(parent)];
    if (best < 0) {
      if (s >= 0) {
        const auto last = static_cast<std::int32_t>(frontier_.size() - 1);
        const std::int32_t moved_parent =
            tree_[static_cast<std::size_t>(frontier_[static_cast<std::size_t>(last)])].parent;
        frontier_[static_cast<std::size_t>(s)] = frontier_[static_cast<std::size_t>(last)];
        frontier_key_[static_cast<std::size_t>(s)] = frontier_key_[static_cast<std::size_t>(last)];
        slot_[static_cast<std::size_t>(moved_parent)] = s;
        frontier_.pop_back();
        frontier_key_.pop_back();
        s = -1;
      }
      return;
    }
    if (s < 0) {
      s = static_cast<std::int32_t>(frontier_.size());
      frontier_.push_back(best);
      frontier_key_.push_back(0.0f);
    } else {
      frontier_[static_cast<std::size_t>(s)] = best;
    }
  }

  void refreshKeys(std::int32_t from) {
    for (std::int32_t i = from; i >= 0; i = tree_[static_cast<std::size_t>(i)].parent) {
      const std::int32_t s = slot_[static_cast<std::size_t>(i)];
      if (s >= 0) {
        frontier_key_[static_cast<std::size_t>(s)] =
            leafUcb(frontier_[static_cast<std::size_t>(s)], tree_[static_cast<std::size_t>(i)].visits);
      }
    }
  }

  // Highest key; ties go to the lowest node index so the result does not depend on slot order. Keys are
  // floats (the header's buffer type): UCBs closer than a float's precision count as ties.
  std::int32_t selectFrontier() const {
    std::size_t best = 0;
    for (std::size_t s = 1; s < frontier_key_.size(); ++s) {
      if (frontier_key_[s] > frontier_key_[best] ||
          (frontier_key_[s] == frontier_key_[best] && frontier_[s] < frontier_[best])) {
        best = s;
      }
    }
    return frontier_[best];
  }

  void runTree(const StopCondition& stop) {
    float q[128];
    frontier_.clear();
    frontier_key_.clear();
    slot_.assign(tree_.capacity(), -1);
    std::int32_t node = 0;
    for (;;) {
      expand(node, q);
      const std::int32_t parent = tree_[static_cast<std::size_t>(node)].parent;
      if (parent >= 0) {
        setSlot(parent);
      }
      setSlot(node);
      refreshKeys(node);
      if (frontier_.empty() || out_.stats.expansions >= max_expansions_ || stopNow(stop)) {
        break;
      }
      node = selectFrontier();
    }
    chooseTreeGoal();
  }

  void chooseTreeGoal() {
    std::int32_t best_ok = -1, best_occluded = -1;
    auto better = [&](std::int32_t cand, std::int32_t best) {
      if (best < 0) {
        return true;
      }
      const Node& c = tree_[static_cast<std::size_t>(cand)];
      const Node& b = tree_[static_cast<std::size_t>(best)];
      if (c.depth != b.depth) {
        return c.depth > b.depth;
      }
      return c.value / c.visits > b.value / b.visits;
    };
    for (std::size_t i = 1; i < tree_.size(); ++i) {
      const Node& n = tree_[i];
      const auto idx = static_cast<std::int32_t>(i);
      if (n.status == NodeStatus::Ok && better(idx, best_ok)) {
        best_ok = idx;
      } else if (n.status == NodeStatus::Occluded && better(idx, best_occluded)) {
        best_occluded = idx;
      }
    }
    if (best_ok >= 0) {
      finish(best_ok, {});
    } else if (best_occluded >= 0) {
      finish(best_occluded, "person occluded on every branch");
    } else {
      out_.status = PlanStatus::NoGoal;
      out_.reason = "every move from the robot pose collides";
    }
  }

  void runGreedy(const StopCondition& stop) {
    float q[128];
    std::int32_t node = 0;
    for (int step = 0; step < config_.max_depth; ++step) {
      expand(node, q);
      const Node& p = tree_[static_cast<std::size_t>(node)];
      std::int32_t next = -1;
      for (std::int32_t c = p.first_child; c < p.first_child + p.child_count; ++c) {
        const Node& n = tree_[static_cast<std::size_t>(c)];
        if (n.status == NodeStatus::Collision) {
          continue;
        }
        if (next < 0) {
          next = c;
          continue;
        }
        const Node& b = tree_[static_cast<std::size_t>(next)];
        const bool ok = n.status == NodeStatus::Ok, best_ok = b.status == NodeStatus::Ok;
        if ((ok && !best_ok) || (ok == best_ok && q[n.action] > q[b.action])) {
          next = c;
        }
      }
      if (next < 0) {
        break;
      }
      node = next;
      if (stopNow(stop)) {
        break;
      }
    }
    if (node == 0) {
      out_.status = PlanStatus::NoGoal;
      out_.reason = "every move from the robot pose collides";
      return;
    }
    finish(node, tree_[static_cast<std::size_t>(node)].status == NodeStatus::Occluded
                     ? "person occluded at the goal"
                     : std::string());
  }

  void finish(std::int32_t goal, std::string reason) {
    const Node& g = tree_[static_cast<std::size_t>(goal)];
    out_.status = PlanStatus::Ok;
    out_.reason = std::move(reason);
    out_.goal = g.robot;
    out_.goal_node = goal;
    out_.value = g.value / g.visits;
    slot_.clear();
    tree_.pathTo(goal, slot_);
    for (std::int32_t i : slot_) {
      out_.path.push_back(tree_[static_cast<std::size_t>(i)].robot);
    }
  }

  int max_expansions_;
  const World& world_;
  const SearchConfig& config_;
  const QNet* qnet_;
  QNet::Workspace& ws_;
  std::vector<std::int32_t>& frontier_;
  std::vector<float>& frontier_key_;
  std::vector<std::int32_t>& slot_;
  PlanResult& out_;
  SearchTree& tree_;
  std::size_t actions_;
  double radius_;
  std::mt19937_64 rng_;
};

}  // namespace

Planner::Planner(std::shared_ptr<const QNet> qnet, std::shared_ptr<const QNet> lead_qnet)
    : qnet_(std::move(qnet)), lead_qnet_(std::move(lead_qnet)) {}
Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

PlanResult Planner::plan(const PlanRequest& request, const World& world, const SearchConfig& config,
                         const StopCondition& stop) {
  PlanResult out;
  plan(request, world, config, stop, out);
  return out;
}

PlanStatus Planner::plan(const PlanRequest& request, const World& world, const SearchConfig& config,
                         const StopCondition& stop, PlanResult& out) {
  config.validate();
  const auto start = std::chrono::steady_clock::now();
  out.status = PlanStatus::InvalidRequest;
  out.reason.clear();
  out.goal = {};
  out.goal_node = -1;
  out.value = 0.0;
  out.path.clear();
  out.human_prediction.clear();
  out.tree.clear();
  out.stats = {};
  auto invalid = [&](std::string reason) {
    out.status = PlanStatus::InvalidRequest;
    out.reason = std::move(reason);
    out.human_prediction.clear();
    out.stats.elapsed_us =
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start)
            .count();
    return out.status;
  };

  const bool tree_net = config.method == SearchMethod::MctsDrl || config.method == SearchMethod::Drl;
  const bool lead_net = config.method == SearchMethod::Lead && config.leaf == LeafValue::Net;
  const QNet* net = lead_net && lead_qnet_ ? lead_qnet_.get() : qnet_.get();
  const bool needs_net = tree_net || lead_net;
  if (needs_net && net == nullptr) {
    return invalid(std::string("method ") + toString(config.method) +
                   " needs a Q-network and none is loaded");
  }
  if (tree_net && static_cast<std::size_t>(qnet_->actionCount()) != config.action_turns.size()) {
    return invalid("the Q-network has " + std::to_string(qnet_->actionCount()) +
                   " actions but action_turns has " + std::to_string(config.action_turns.size()));
  }
  if (stop.max_expansions < 1 || stop.max_expansions > kMaxExpansions) {
    return invalid("max_expansions must be in [1, " + std::to_string(kMaxExpansions) + "], got " +
                   std::to_string(stop.max_expansions));
  }
  if (!finitePose(request.robot)) {
    return invalid("robot pose has a non-finite number");
  }
  if (!request.prediction.empty()) {
    for (std::size_t i = 0; i < request.prediction.size(); ++i) {
      const TimedPose& p = request.prediction[i];
      if (!std::isfinite(p.t) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
        return invalid("prediction[" + std::to_string(i) + "] has a non-finite number");
      }
    }
    // The poses used per depth: the given ones, the last repeated up to max_depth (Lead looks further).
    person_.clear();
    for (int k = 0; k <= predictionSteps(config); ++k) {
      const TimedPose& p =
          request.prediction[std::min(static_cast<std::size_t>(k), request.prediction.size() - 1)];
      person_.push_back({p.t, p.x, p.y, wrapAngle(p.theta)});
    }
  } else {
    if (std::string error = validateHistory(request.history); !error.empty()) {
      return invalid("history: " + error);
    }
    const double newest = request.history.back().t;
    if (request.now && !(std::isfinite(*request.now) && std::fabs(*request.now) <= kMaxTime)) {
      return invalid("now is not a finite number within 1e12 s");
    }
    const double t_from = request.now ? std::max(*request.now, newest) : newest;
    if (t_from - newest > kMaxHistoryAge) {
      return invalid("history: the newest sample is " + std::to_string(t_from - newest) +
                     " s older than now (at most " + std::to_string(kMaxHistoryAge) + " s)");
    }
    PredictorConfig pc;
    pc.kind = config.predictor;
    pc.time_step = config.time_step;
    if (config.method == SearchMethod::Lead) pc.max_heading_std = config.heading_hold;
    PredictionInfo info;
    person_ = HumanPredictor(pc).predict(request.history, predictionSteps(config), t_from, &info);
    if (config.method == SearchMethod::Lead) faceRobotIfHeadingUnknown(info, request.robot, person_);
  }
  if (config.method == SearchMethod::Lead) {
    if (config.map_aware_prediction) {
      predictAlongFreeSpace(world, config.person_clearance, person_, person_field_, hypotheses_);
    } else {
      hypotheses_.assign(1, Hypothesis{person_, 1.0});
    }
    person_ = hypotheses_.front().poses;
  }
  out.human_prediction.assign(person_.begin(), person_.begin() + config.max_depth + 1);

  people_.clear();
  bodies_.clear();
  for (std::size_t i = 0; i < request.people.size(); ++i) {
    const PersonDisc& p = request.people[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !(std::isfinite(p.radius) && p.radius > 0.0) ||
        !std::isfinite(p.vx) || !std::isfinite(p.vy)) {
      return invalid("people[" + std::to_string(i) + "] has a non-finite number or a radius not above 0");
    }
    const double to_robot = std::hypot(p.x - request.robot.x, p.y - request.robot.y);
    const TimedPose& now = out.human_prediction.front();
    if (to_robot > kPeopleRange || std::hypot(p.x - now.x, p.y - now.y) < config.sight.person_radius)
      continue;
    // Lead moves everyone along their velocity (standing: none), step by step, and prices a step on them
    // rather than walling them in: with walls where people stood, the closed-loop crowd family lost the
    // person more often and spent less time at 1-2 m (planner/README.md, "Other people").
    if (config.method == SearchMethod::Lead) {
      bodies_.push_back(p);
      continue;
    }
    // A robot touching someone plans away from them: the disc keeps room for the robot's footprint and its
    // first moves.
    const double radius = std::min(p.radius, to_robot - config.robot_radius - kPersonStartGap);
    if (radius >= kMinPersonRadius) people_.push_back({p.x, p.y, radius});
  }
  const PeopleWorld with_people(world, people_);
  const World& planned = people_.empty() ? world : static_cast<const World&>(with_people);

  const std::size_t actions = config.action_turns.size();
  const std::size_t expansions = config.method == SearchMethod::Drl
                                     ? static_cast<std::size_t>(config.max_depth)
                                     : static_cast<std::size_t>(stop.max_expansions);
  const std::size_t budget = fullTreeSize(actions, config.max_depth, 1 + actions * expansions);
  out.tree.reserve(budget);

  Node root;
  root.robot = {request.robot.x, request.robot.y, wrapAngle(request.robot.theta)};
  const TimedPose& h0 = out.human_prediction.front();
  root.human = toPose(h0);
  root.visits = 1;
  root.value = 0.0;
  root.depth = 0;
  out.tree.add(root);

  // Only contact makes the root a collision: inside the safety margin, moves that lead out are still planned.
  // Decided on the exact distance: the grid's lower bound can be a cell and a half short, and a robot refused
  // there gets the same answer at every plan.
  const double root_clearance = world.exactClearance(root.robot.x, root.robot.y, config.robot_radius);
  if (!(root_clearance > 0.0 && root_clearance >= config.robot_radius)) {
    out.status = PlanStatus::NoGoal;
    out.reason = "robot pose is in collision";
  } else if (config.method == SearchMethod::Lead) {
    if (!lead_) lead_ = std::make_unique<detail::LeadScratch>();
    detail::planLead(planned, config, hypotheses_, bodies_, lead_net ? net : nullptr, ws_, *lead_, out);
  } else {
    Search search(planned, config, needs_net ? qnet_.get() : nullptr, ws_, frontier_, frontier_key_, scratch_,
                  stop.max_expansions, out);
    search.run(stop);
  }
  out.stats.nodes = static_cast<int>(out.tree.size());
  out.stats.elapsed_us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start).count();
  return out.status;
}

}  // namespace followahead
