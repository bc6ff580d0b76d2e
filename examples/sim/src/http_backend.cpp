// fa-sim's --server mode: plans through the C++ client library (followahead_client), which speaks the API
// with its one codec, instead of JSON of its own.
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "followahead/client/client.hpp"
#include "followahead/occupancy_grid.hpp"
#include "followahead/sim/simulator.hpp"

namespace followahead::sim {

struct HttpBackend::Impl {
  std::string url;
  std::string map_id;
  std::unique_ptr<client::Client> client;
};

namespace {

// The map upload needs the server's write token: the file FA_WRITE_TOKEN_FILE names, as for fa-server itself.
std::string writeToken() {
  const char* path = std::getenv("FA_WRITE_TOKEN_FILE");
  if (path == nullptr || *path == '\0') return {};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string("FA_WRITE_TOKEN_FILE: cannot read ") + path);
  std::string token((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' '))
    token.pop_back();
  return token;
}

template <class T>
T& valueOr(client::Result<T>& result, const std::string& what) {
  if (!result) throw std::runtime_error(what + ": " + result.error().message());
  return result.value();
}

}  // namespace

HttpBackend::HttpBackend(const std::string& url, std::string map_id, const World* world) : impl_(new Impl) {
  impl_->url = url;
  impl_->map_id = std::move(map_id);
  client::ClientConfig config;
  config.base_url = url;
  config.read_timeout = 30.0;
  config.max_attempts = 1;  // a simulation step that fails is a failed run, not something to retry
  config.bearer_token = writeToken();
  impl_->client = std::make_unique<client::Client>(config);
  auto ready = impl_->client->ready();
  valueOr(ready, "fa-server at " + url + " is not ready (GET /readyz)");
  if (impl_->map_id.empty()) return;
  const auto* grid = dynamic_cast<const OccupancyGrid*>(world);
  if (grid == nullptr) throw std::runtime_error("HttpBackend: only occupancy-grid maps can be uploaded");
  // nav_msgs/OccupancyGrid semantics: -1 unknown, 0 free, 100 occupied, row-major from the origin.
  const GridInfo& info = grid->info();
  client::OccupancyGridMap map;
  map.resolution = info.resolution;
  map.width = info.width;
  map.height = info.height;
  map.origin = {info.origin.x, info.origin.y, info.origin.theta};
  map.data.reserve(static_cast<std::size_t>(info.width) * static_cast<std::size_t>(info.height));
  for (int cy = 0; cy < info.height; ++cy) {
    for (int cx = 0; cx < info.width; ++cx) {
      const CellState c = grid->cell(cx, cy);
      map.data.push_back(c == CellState::Free ? 0 : c == CellState::Occupied ? 100 : -1);
    }
  }
  auto stored = impl_->client->putMap(impl_->map_id, map);
  valueOr(stored, "PUT /v1/maps/" + impl_->map_id);
}

HttpBackend::~HttpBackend() = default;

std::string HttpBackend::describe() const { return "server " + impl_->url; }

void HttpBackend::plan(const PlanRequest& request, const SearchConfig& config, int expansions, bool use_map,
                       PlanResult& out) {
  client::PlanRequest r;
  r.robot = {request.robot.x, request.robot.y, request.robot.theta};
  for (const HumanSample& s : request.history) r.history.push_back({s.t, s.x, s.y, s.theta});
  for (const TimedPose& p : request.prediction) r.prediction.push_back({p.t, p.x, p.y, p.theta});
  for (const PersonDisc& p : request.people) {
    api::Person q{p.x, p.y, p.radius, std::nullopt, std::nullopt};
    if (p.vx != 0.0 || p.vy != 0.0) {
      q.vx = p.vx;
      q.vy = p.vy;
    }
    r.people.push_back(q);
  }
  if (use_map && !impl_->map_id.empty()) r.map_id = impl_->map_id;
  client::PlanOptions& o = r.options;
  o.method = toString(config.method);
  o.expansions = expansions;
  o.depth = config.max_depth;
  o.predictor = toString(config.predictor);
  o.robot_radius = config.robot_radius;
  o.safety_margin = config.safety_margin;
  o.tree = "path";
  // Only the random rollouts read the seed; leaving it out elsewhere keeps those requests minimal.
  if (config.method == SearchMethod::Mcts || config.leaf == LeafValue::Rollout) o.seed = config.seed;
  r.now = request.now;
  if (config.method == SearchMethod::Lead) {
    o.max_speed = config.max_speed;
    o.acceleration = config.acceleration;
    o.lead_distance = config.lead_distance;
    o.leaf = toString(config.leaf);
    o.map_aware_prediction = config.map_aware_prediction;
    o.person_spread = config.person_spread;
    o.person_spread_rate = config.person_spread_rate;
    o.reward_floor = config.reward_floor;
    o.keep_pace = config.keep_pace;
    o.follow_behind = config.follow_behind;
    o.formation_tail = config.formation_tail;
    o.person_radius = config.person_radius;
    o.occlusion_penalty = config.occlusion_penalty;
    o.person_margin_cost = config.person_margin_cost;
    o.heading_hold = config.heading_hold;
    o.leaf_near_obstacles = config.leaf_near_obstacles;
  }

  auto result = impl_->client->plan(r);
  const client::PlanAnswer& a = valueOr(result, "POST /v1/plan");
  out.path.clear();
  out.reason.clear();
  out.status = a.ok ? PlanStatus::Ok : PlanStatus::NoGoal;
  if (a.ok) {
    out.goal = {a.goal->x, a.goal->y, a.goal->theta};
    for (const client::Pose& p : a.path) out.path.push_back({p.x, p.y, p.theta});
  } else {
    out.reason = a.reason;
  }
  out.stats.expansions = a.stats.expansions;
  out.stats.nodes = a.stats.nodes;
  out.stats.elapsed_us = static_cast<std::int64_t>(a.stats.plan_ms * 1000.0);
}

}  // namespace followahead::sim
