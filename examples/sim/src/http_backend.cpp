#include <stdexcept>

// The planner headers (Eigen) come before httplib.h: a macro pulled in by httplib's OpenSSL headers breaks
// Eigen's product kernels when Eigen is parsed after it.
#include "followahead/occupancy_grid.hpp"
#include "followahead/sim/simulator.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace followahead::sim {

using nlohmann::json;

struct HttpBackend::Impl {
  std::string url;
  std::string map_id;
  std::unique_ptr<httplib::Client> client;
};

namespace {

json poseJson(const Pose2D& p) { return json{{"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }
Pose2D poseFrom(const json& j) { return Pose2D{j.at("x").get<double>(), j.at("y").get<double>(), j.at("theta").get<double>()}; }

[[noreturn]] void fail(const std::string& what, const httplib::Result& res) {
  if (!res) throw std::runtime_error(what + ": " + httplib::to_string(res.error()));
  throw std::runtime_error(what + ": HTTP " + std::to_string(res->status) + ": " + res->body.substr(0, 400));
}

}  // namespace

HttpBackend::HttpBackend(const std::string& url, std::string map_id, const World* world) : impl_(new Impl) {
  impl_->url = url;
  impl_->map_id = std::move(map_id);
  impl_->client = std::make_unique<httplib::Client>(url);
  impl_->client->set_tcp_nodelay(true);
  impl_->client->set_keep_alive(true);
  impl_->client->set_read_timeout(30, 0);
  auto live = impl_->client->Get("/livez");
  if (!live || live->status != 200) fail("fa-server at " + url + " is not alive (GET /livez)", live);
  if (impl_->map_id.empty()) return;
  const auto* grid = dynamic_cast<const OccupancyGrid*>(world);
  if (grid == nullptr) throw std::runtime_error("HttpBackend: only occupancy-grid maps can be uploaded");
  // nav_msgs/OccupancyGrid semantics: -1 unknown, 0 free, 100 occupied, row-major from the origin.
  const GridInfo& info = grid->info();
  std::string data;
  data.reserve(static_cast<std::size_t>(info.width) * info.height * 3 + 2);
  data += '[';
  for (int cy = 0; cy < info.height; ++cy) {
    for (int cx = 0; cx < info.width; ++cx) {
      const CellState c = grid->cell(cx, cy);
      if (cx || cy) data += ',';
      data += c == CellState::Free ? "0" : c == CellState::Occupied ? "100" : "-1";
    }
  }
  data += ']';
  json body{{"resolution", info.resolution}, {"width", info.width}, {"height", info.height},
            {"origin", poseJson(info.origin)}};
  std::string text = body.dump();
  text.pop_back();  // splice the pre-built data array in without a json array of a million values
  text += ",\"data\":" + data + "}";
  auto res = impl_->client->Put("/v1/maps/" + impl_->map_id, text, "application/json");
  if (!res || res->status / 100 != 2) fail("PUT /v1/maps/" + impl_->map_id, res);
}

HttpBackend::~HttpBackend() = default;

std::string HttpBackend::describe() const { return "server " + impl_->url; }

void HttpBackend::plan(const PlanRequest& request, const SearchConfig& config, int expansions, bool use_map,
                       PlanResult& out) {
  json hist = json::array();
  for (const HumanSample& s : request.history) {
    json j{{"t", s.t}, {"x", s.x}, {"y", s.y}};
    if (s.theta) j["theta"] = *s.theta;
    hist.push_back(std::move(j));
  }
  json body{{"robot", poseJson(request.robot)},
            {"human", {{"history", hist}}},
            {"options",
             {{"method", toString(config.method)},
              {"expansions", expansions},
              {"depth", config.max_depth},
              {"predictor", toString(config.predictor)},
              {"robot_radius", config.robot_radius},
              {"safety_margin", config.safety_margin},
              {"tree", "path"}}}};
  // Only the random method reads the seed; leaving it out elsewhere keeps those requests minimal.
  if (config.method == SearchMethod::Mcts) body["options"]["seed"] = config.seed;
  if (use_map && !impl_->map_id.empty()) body["map"] = json{{"id", impl_->map_id}};
  if (!request.prediction.empty()) {
    json pred = json::array();
    for (const TimedPose& p : request.prediction)
      pred.push_back({{"t", p.t}, {"x", p.x}, {"y", p.y}, {"theta", p.theta}});
    body["human"]["prediction"] = std::move(pred);
  }
  auto res = impl_->client->Post("/v1/plan", body.dump(), "application/json");
  if (!res || res->status != 200) fail("POST /v1/plan", res);
  json ans;
  try {
    ans = json::parse(res->body);
    out.path.clear();
    out.reason.clear();
    const std::string status = ans.at("status").get<std::string>();
    out.status = status == "ok" ? PlanStatus::Ok : PlanStatus::NoGoal;
    if (out.status == PlanStatus::Ok) {
      out.goal = poseFrom(ans.at("goal"));
      for (const json& p : ans.value("path", json::array())) out.path.push_back(poseFrom(p));
    } else {
      out.reason = ans.value("reason", "");
    }
    const json& st = ans.at("stats");
    out.stats.expansions = st.value("expansions", 0);
    out.stats.nodes = st.value("nodes", 0);
    out.stats.elapsed_us = static_cast<std::int64_t>(st.value("plan_ms", 0.0) * 1000.0);
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("POST /v1/plan: unexpected answer: ") + e.what());
  }
}

}  // namespace followahead::sim
