// POST /v1/plan and POST /v1/plan/render: one pipeline (decode, map, plan) and two ways to write its answer.
#include <charconv>
#include <cstdio>

#include "followahead/api/codec.hpp"
#include "followahead/io/plan_render.hpp"
#include "followahead/server/plan_api.hpp"
#include "routes.hpp"

namespace followahead::server::routes {
namespace {

// A plan the answer may be written from: its query, the world it ran in (kept alive with its map), timings.
struct Planned {
  PlanQuery query;
  std::shared_ptr<const LoadedMap> map;  // keeps the map alive even if evicted meanwhile
  const World* world = nullptr;
  PlanMapInfo map_info;
  Clock::time_point decoded, planned;
  double plan_ms = 0.0;
};

Planned plan(const Request& request, RouteContext& ctx, ServiceState& s, const char* route) {
  requireJsonBody(request, route);
  Planned p;
  if (auto problem = decodePlanRequest(request.body, s.validator, s.config.max_expansions, p.query))
    throw ProblemError(std::move(*problem));
  static const FreeSpace free_space;
  p.world = &free_space;
  if (p.query.map_id) {
    try {
      auto lookup = s.maps.get(*p.query.map_id);
      p.map = std::move(lookup.map);
      p.map_info = {p.map->id, p.map->version, lookup.hit ? "hit" : "miss"};
      p.world = p.map->world.get();
    } catch (const MapNotFound& e) {
      throw ProblemError(ProblemKind::NotFound, e.what(), {{"/map/id", "no such map"}});
    } catch (const MapUnreadable& e) {
      throw ProblemError(ProblemKind::Unprocessable, e.what(), {{"/map/id", "the map cannot be loaded"}});
    }
  }
  p.decoded = Clock::now();
  StopCondition stop;
  stop.max_expansions = p.query.expansions;
  if (p.query.deadline_ms)
    stop.deadline =
        p.decoded + std::chrono::microseconds(static_cast<std::int64_t>(*p.query.deadline_ms * 1000.0));
  PlannerSlot& slot = *ctx.planner;
  const PlanStatus status = slot.planner.plan(p.query.request, *p.world, p.query.config, stop, slot.result);
  p.planned = Clock::now();
  const double seconds = std::chrono::duration<double>(p.planned - p.decoded).count();
  p.plan_ms = seconds * 1e3;
  s.metrics.observePlan(seconds, static_cast<int>(slot.result.tree.size()), toString(status));
  if (auto kind = problemFor(status))
    throw ProblemError(*kind, slot.result.reason, {{"", slot.result.reason}});
  return p;
}

// Where the handler's time went (W3C Server-Timing, milliseconds): wait = the planner queue, decode = parse +
// schema + checks + map lookup, plan = the planner, write = the answer (JSON, or PNG for render).
void serverTiming(Response& r, const Request& request, const RouteContext& ctx, const Planned& p) {
  auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
  char timing[160];
  std::snprintf(timing, sizeof timing, "wait;dur=%.3f, decode;dur=%.3f, plan;dur=%.3f, write;dur=%.3f",
                ms(ctx.started - request.received), ms(p.decoded - ctx.started), ms(p.planned - p.decoded),
                ms(Clock::now() - p.planned));
  r.header("Server-Timing", timing);
}

std::string formatNumber(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : "0";
}

// An integer query parameter in [lo, hi]; records a problem otherwise.
void intParam(const Request& request, const char* name, int lo, int hi, int& out, Problem& bad) {
  const auto text = request.param(name);
  if (!text) return;
  int v = 0;
  auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), v);
  if (ec != std::errc() || end != text->data() + text->size() || v < lo || v > hi) {
    bad.errors.push_back({"", "query parameter '" + std::string(name) + "' must be an integer in [" +
                                  std::to_string(lo) + ", " + std::to_string(hi) + "]"});
    return;
  }
  out = v;
}

void boolParam(const Request& request, const char* name, bool& out, Problem& bad) {
  const auto v = request.param(name);
  if (!v) return;
  if (*v == "1" || *v == "true") {
    out = true;
  } else if (*v == "0" || *v == "false") {
    out = false;
  } else {
    bad.errors.push_back({"", "query parameter '" + std::string(name) + "' must be 0, 1, true or false"});
  }
}

Response planJson(const Request& request, RouteContext& ctx, ServiceState& s) {
  const Planned p = plan(request, ctx, s, "POST /v1/plan");
  thread_local api::PlanAnswer answer;  // reused: its vectors keep their capacity
  toAnswer(ctx.planner->result, p.query.tree, p.map_info, p.plan_ms, answer);
  Response r = jsonAnswer(Success::Ok, {});
  api::writePlanAnswer(answer, r.body);
  serverTiming(r, request, ctx, p);
  return r;
}

Response planPng(const Request& request, RouteContext& ctx, ServiceState& s) {
  io::RenderOptions options;
  Problem bad;
  intParam(request, "max_size", 64, 4096, options.max_size, bad);
  intParam(request, "min_size", 16, 4096, options.min_size, bad);
  options.min_size = std::min(options.min_size, options.max_size);
  boolParam(request, "legend", options.legend, bad);
  boolParam(request, "scale_bar", options.scale_bar, bad);
  throwIfBad(bad);
  const Planned p = plan(request, ctx, s, "POST /v1/plan/render");
  const PlanResult& result = ctx.planner->result;
  const auto png = io::renderPlanPng(*p.world, p.query.request, result, options);
  Response r{httpStatus(Success::Ok), "image/png", std::string(png.begin(), png.end()), {}, false};
  r.header("X-Plan-Status", toString(result.status)).header("X-Plan-Ms", formatNumber(p.plan_ms));
  if (!p.map_info.id.empty()) r.header("X-Map-Version", std::to_string(p.map_info.version));
  serverTiming(r, request, ctx, p);
  return r;
}

}  // namespace

void addPlanRoutes(Router& router, ServiceState& s) {
  router.add("POST", "/v1/plan", Work::Planner,
             [&s](const Request& q, RouteContext& c) { return planJson(q, c, s); });
  router.add("POST", "/v1/plan/render", Work::Planner,
             [&s](const Request& q, RouteContext& c) { return planPng(q, c, s); });
}

}  // namespace followahead::server::routes
