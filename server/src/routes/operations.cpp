// GET /livez, /healthz, /readyz, /metrics, /v1/info: constant-time answers, on the I/O thread.
#include "followahead/api/codec.hpp"
#include "followahead/io/weights_io.hpp"
#include "routes.hpp"

namespace followahead::server::routes {
namespace {

api::Info::Weights weightsInfo(const QNet& net, const std::string& sha256, const std::string& path) {
  const QNetWeights& w = net.weights();
  api::Info::Weights out;
  out.sha256 = sha256;
  out.path = path;
  out.observation = io::observationName(w.observation);
  for (const auto& l : w.layers)
    out.layers.push_back({static_cast<int>(l.weight.cols()), static_cast<int>(l.weight.rows()),
                          io::activationName(l.activation)});
  out.parameters = static_cast<long long>(net.parameterCount());
  out.action_turns = w.action_turns;
  out.step_length = w.step_length;
  out.time_step = w.time_step;
  for (const auto& [k, v] : w.metadata) out.metadata[k] = v;
  return out;
}

// /v1/info is the same document for the whole run: built once.
std::string infoJson(const ServiceState& s) {
  api::Info info;
  info.version = buildInfo().version;
  info.weights = weightsInfo(*s.qnet, s.weights_sha256, s.config.weights.string());
  if (s.lead_qnet)
    info.lead_weights = weightsInfo(*s.lead_qnet, s.lead_weights_sha256, s.config.lead_weights.string());
  info.methods = {"lead", "mcts_drl", "mcts", "drl"};
  const SearchConfig d = SearchConfig::lead();
  info.planner = {toString(d.method),
                  StopCondition{}.max_expansions,
                  d.max_depth,
                  d.exploration,
                  d.time_step,
                  d.step_length,
                  d.action_turns,
                  toString(d.predictor),
                  d.robot_radius,
                  d.safety_margin,
                  "full",
                  d.seed,
                  d.max_speed,
                  d.acceleration,
                  d.lead_distance,
                  toString(d.leaf),
                  d.map_aware_prediction,
                  d.person_spread,
                  d.person_spread_rate,
                  d.reward_floor,
                  d.keep_pace,
                  d.follow_behind,
                  d.formation_tail,
                  d.person_radius,
                  d.occlusion_penalty,
                  d.person_margin_cost,
                  d.heading_hold,
                  d.leaf_near_obstacles};
  info.limits.max_expansions = s.config.max_expansions;
  info.limits.max_body_kb = static_cast<long long>(s.config.max_body_kb);
  info.limits.max_map_pixels = s.config.max_map_pixels;
  info.limits.planner_threads = s.config.effectiveThreads();
  info.limits.queue = s.config.effectiveQueue();
  info.limits.map_cache_mb = static_cast<long long>(s.config.map_cache_mb);
  info.limits.max_connections = s.config.max_connections;
  info.map_writes = s.auth.writable();
  return api::toJson(info).dump();
}

Response ready(const ServiceState& s) {
  if (!s.ready.load()) throw ProblemError(ProblemKind::ShuttingDown, "not ready");
  return jsonAnswer(Success::Ok, R"({"status":"ready"})");
}

}  // namespace

void addOperationRoutes(Router& router, ServiceState& s) {
  auto alive = [](const Request&, RouteContext&) { return jsonAnswer(Success::Ok, R"({"status":"alive"})"); };
  router.add("GET", "/livez", Work::Inline, alive);
  router.add("GET", "/healthz", Work::Inline, alive);
  router.add("GET", "/readyz", Work::Inline, [&s](const Request&, RouteContext&) { return ready(s); });
  router.add("GET", "/metrics", Work::Inline, [&s](const Request&, RouteContext&) {
    if (s.planner_load) {
      const auto [running, queued] = s.planner_load();
      s.metrics.setInFlight(running, queued);
    }
    return Response{httpStatus(Success::Ok),
                    "text/plain; version=0.0.4; charset=utf-8",
                    s.metrics.render(s.maps.counters()),
                    {},
                    false};
  });
  router.add("GET", "/v1/info", Work::Inline,
             [info = infoJson(s)](const Request&, RouteContext&) { return jsonAnswer(Success::Ok, info); });
}

}  // namespace followahead::server::routes
