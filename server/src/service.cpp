#include "followahead/server/service.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <httplib.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "deadline_server.hpp"
#include "followahead/io/weights_io.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace followahead::server {

PlannerPool::PlannerPool(std::shared_ptr<const QNet> qnet, int planners, int queue) : queue_limit_(queue) {
  for (int i = 0; i < planners; ++i) {
    slots_.push_back(std::make_unique<Slot>(qnet));
    free_.push_back(slots_.back().get());
  }
}

PlannerPool::Slot* PlannerPool::acquire() {
  std::unique_lock lock(mutex_);
  if (free_.empty()) {
    if (waiting_ >= queue_limit_) return nullptr;
    ++waiting_;
    cv_.wait(lock, [&] { return !free_.empty(); });
    --waiting_;
  }
  Slot* s = free_.back();
  free_.pop_back();
  return s;
}

void PlannerPool::release(Slot* slot) {
  {
    std::lock_guard lock(mutex_);
    free_.push_back(slot);
  }
  cv_.notify_one();
}

int PlannerPool::running() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(slots_.size() - free_.size());
}

int PlannerPool::queued() const {
  std::lock_guard lock(mutex_);
  return waiting_;
}

namespace {

std::shared_ptr<const QNet> loadWeights(const fs::path& path, std::string& sha256) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StartupError("weights file " + path.string() + " cannot be opened");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  sha256 = io::sha256Hex(bytes.str());
  try {
    return std::make_shared<const QNet>(io::parseWeightsJson(bytes.str()));
  } catch (const std::exception& e) {
    throw StartupError("weights file " + path.string() + " is not usable: " + e.what());
  }
}

// The route pattern of a path, for metrics labels (bounded cardinality: map ids never become labels).
std::string routeOf(const std::string& path) {
  static const char* fixed[] = {"/livez",   "/healthz", "/readyz",         "/metrics", "/v1/info",
                                "/v1/plan", "/v1/maps", "/v1/plan/render", "/",        "/viewer"};
  for (const char* f : fixed)
    if (path == f) return f;
  if (path.rfind("/v1/maps/", 0) == 0) {
    const std::size_t slash = path.find('/', 9);
    if (slash == std::string::npos) return "/v1/maps/{id}";
    if (path.compare(slash, std::string::npos, "/image") == 0) return "/v1/maps/{id}/image";
  }
  // The viewer's static files are a fixed set, but a label per file is noise: one label for all of them.
  if (path.rfind("/viewer/", 0) == 0) return "/viewer/{file}";
  return "other";
}

bool mediaTypeIs(const httplib::Request& req, const char* type) {
  std::string ct = req.get_header_value("Content-Type");
  ct = ct.substr(0, ct.find(';'));
  while (!ct.empty() && ct.back() == ' ') ct.pop_back();
  for (auto& c : ct) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ct == type;
}

std::string newRequestId(std::uint64_t counter) {
  thread_local std::mt19937_64 gen{std::random_device{}()};
  char buf[40];
  std::snprintf(buf, sizeof buf, "%08llx-%06llx", static_cast<unsigned long long>(gen() & 0xffffffffULL),
                static_cast<unsigned long long>(counter & 0xffffffULL));
  return buf;
}

// A caller's X-Request-ID is echoed if it is short printable ASCII; anything else is replaced.
bool usableRequestId(const std::string& id) {
  if (id.empty() || id.size() > 128) return false;
  for (char c : id)
    if (c < 0x21 || c > 0x7e) return false;
  return true;
}

void sendProblem(httplib::Response& res, const httplib::Request& req, const Problem& p) {
  res.status = httpStatus(p.kind);
  res.set_content(problemJson(p, req.path, res.get_header_value("X-Request-ID")), "application/problem+json");
}

void sendJson(httplib::Response& res, int status, const nlohmann::ordered_json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

nlohmann::ordered_json poseJson(const Pose2D& p) { return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }

nlohmann::ordered_json listingJson(const MapListing& m) {
  nlohmann::ordered_json j;
  j["id"] = m.id;
  j["kind"] = toString(m.kind);
  j["format"] = toString(m.format);
  j["resolution"] = m.resolution;
  j["width"] = m.width ? nlohmann::ordered_json(*m.width) : nullptr;
  j["height"] = m.height ? nlohmann::ordered_json(*m.height) : nullptr;
  j["origin"] = m.origin ? poseJson(*m.origin) : nullptr;
  j["bytes"] = m.file_bytes;
  j["memory_bytes"] = m.memory_bytes ? nlohmann::ordered_json(*m.memory_bytes) : nullptr;
  j["version"] = m.version;
  j["loaded"] = m.loaded;
  return j;
}

nlohmann::ordered_json loadedJson(const LoadedMap& map) { return listingJson(listingOf(map)); }

// A strictly parsed finite double from a query parameter.
std::optional<double> numberParam(const httplib::Request& req, const char* name, std::optional<double> fallback,
                                  Problem& problem) {
  if (!req.has_param(name)) {
    if (!fallback)
      problem.errors.push_back({"", std::string("query parameter '") + name + "' is required"});
    return fallback;
  }
  const std::string text = req.get_param_value(name);
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) {
    problem.errors.push_back({"", std::string("query parameter '") + name + "' is not a finite number"});
    return std::nullopt;
  }
  return v;
}

const char* activationName(Activation a) {
  switch (a) {
    case Activation::Identity: return "identity";
    case Activation::Tanh: return "tanh";
    case Activation::Relu: return "relu";
  }
  return "identity";
}

}  // namespace

Service::Service(ServerConfig config)
    : config_((config.validate(), std::move(config))),
      qnet_(loadWeights(config_.weights, weights_sha256_)),
      maps_(config_.maps, config_.map_cache_mb * 1024 * 1024, config_.max_map_pixels),
      pool_(qnet_, config_.effectiveThreads(), config_.effectiveQueue()),
      // Slow-client guard: a request must arrive within 10 s plus 1 s per 16 KiB (deadline_server.hpp).
      http_(std::make_unique<DeadlineServer>(std::chrono::seconds(10), 16 * 1024)) {
  std::error_code ec;
  if (!fs::is_directory(config_.maps, ec)) throw StartupError("maps folder " + config_.maps.string() + " does not exist");
  routes();
}

Service::~Service() = default;

int Service::bind() {
  const int port = config_.port == 0 ? http_->bind_to_any_port(config_.host)
                                     : (http_->bind_to_port(config_.host, config_.port) ? config_.port : -1);
  if (port < 0)
    throw StartupError("cannot listen on " + config_.host + ":" + std::to_string(config_.port) +
                       " (address in use or not available)");
  port_ = port;
  return port;
}

bool Service::run() {
  if (port_ < 0) bind();
  ready_ = true;
  spdlog::info("listening on http://{}:{} (planners {}, queue {}, connection threads {})", config_.host, port_,
               pool_.planners(), pool_.queueLimit(), config_.effectiveHttpThreads());
  const bool ok = http_->listen_after_bind();
  ready_ = false;
  return ok || stopping_;
}

void Service::stop() {
  stopping_ = true;
  ready_ = false;
  http_->stop();
}

std::string Service::infoJson() const {
  const QNetWeights& w = qnet_->weights();
  nlohmann::ordered_json layers = nlohmann::ordered_json::array();
  for (const auto& l : w.layers)
    layers.push_back({{"inputs", l.weight.cols()}, {"outputs", l.weight.rows()}, {"activation", activationName(l.activation)}});
  nlohmann::ordered_json metadata = nlohmann::ordered_json::object();
  for (const auto& [k, v] : w.metadata) metadata[k] = v;
  const SearchConfig d;
  nlohmann::ordered_json info;
  info["service"] = "followahead";
  info["version"] = FA_VERSION;
  info["weights"] = {{"sha256", weights_sha256_},
                     {"path", config_.weights.string()},
                     {"observation", w.observation == ObservationKind::RobotFramePose ? "robot_frame_pose"
                                                                                     : "robot_frame_pose_sincos"},
                     {"layers", layers},
                     {"parameters", qnet_->parameterCount()},
                     {"action_turns", w.action_turns},
                     {"step_length", w.step_length},
                     {"time_step", w.time_step},
                     {"metadata", metadata}};
  info["planner"] = {{"method", toString(d.method)},
                     {"expansions", StopCondition{}.max_expansions},
                     {"depth", d.max_depth},
                     {"exploration", d.exploration},
                     {"time_step", d.time_step},
                     {"step_length", d.step_length},
                     {"action_turns", d.action_turns},
                     {"predictor", toString(d.predictor)},
                     {"robot_radius", d.robot_radius},
                     {"safety_margin", d.safety_margin},
                     {"tree", "full"},
                     {"seed", d.seed}};
  info["limits"] = {{"max_expansions", config_.max_expansions},
                    {"max_body_kb", config_.max_body_kb},
                    {"max_map_pixels", config_.max_map_pixels},
                    {"planner_threads", pool_.planners()},
                    {"queue", pool_.queueLimit()},
                    {"map_cache_mb", config_.map_cache_mb}};
  return info.dump();
}

void Service::routes() {
  httplib::Server& s = *http_;
  const int http_threads = config_.effectiveHttpThreads();
  static_cast<DeadlineServer&>(s).setConnectionThreads(static_cast<std::size_t>(http_threads));
  s.set_tcp_nodelay(true);  // else Nagle + delayed ACK hold every keep-alive answer ~40 ms (shared/notes/http.md)
  s.set_keep_alive_max_count(1000000);
  s.set_keep_alive_timeout(5);
  s.set_read_timeout(10, 0);
  s.set_write_timeout(10, 0);
  s.set_payload_max_length(config_.max_body_kb * 1024);

  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    const std::string given = req.get_header_value("X-Request-ID");
    res.set_header("X-Request-ID", usableRequestId(given) ? given : newRequestId(++request_counter_));
    return httplib::Server::HandlerResponse::Unhandled;
  });

  // Every 4xx/5xx that no handler gave a body (unknown route, 413, httplib's own 400s) becomes problem+json.
  s.set_error_handler(httplib::Server::HandlerWithResponse([this](const httplib::Request& req, httplib::Response& res) {
    if (!res.has_header("X-Request-ID")) res.set_header("X-Request-ID", newRequestId(++request_counter_));
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    Problem p;
    switch (res.status) {
      case 404: p = {ProblemKind::NotFound, "no route " + req.method + " " + req.path, {}}; break;
      case 413:
        p = {ProblemKind::PayloadTooLarge,
             "the body is larger than this server's limit of " + std::to_string(config_.max_body_kb) + " KiB", {}};
        break;
      case 400: p = {ProblemKind::MalformedJson, "the HTTP request is malformed", {}}; break;
      default: {
        const int status = res.status;
        p = {ProblemKind::Internal, "HTTP error", {}};
        sendProblem(res, req, p);
        res.status = status;
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    sendProblem(res, req, p);
    return httplib::Server::HandlerResponse::Handled;
  }));

  s.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    spdlog::error("unhandled exception in {} {}: {}", req.method, req.path, what);
    sendProblem(res, req, {ProblemKind::Internal, what, {}});
  });

  s.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    const std::string route = routeOf(req.path);
    metrics_.countRequest(req.method, route, res.status);
    if (config_.access_log)
      spdlog::info("{} {} {} {} {}B id={}", req.remote_addr, req.method, req.path, res.status, res.body.size(),
                   res.get_header_value("X-Request-ID"));
  });

  auto methodNotAllowed = [](const char* allow) {
    return [allow](const httplib::Request& req, httplib::Response& res) {
      res.set_header("Allow", allow);
      sendProblem(res, req, {ProblemKind::MethodNotAllowed, req.method + " is not allowed here; use " + allow, {}});
    };
  };
  // Every known path answers 405 (with Allow) to the methods it does not serve.
  auto only = [&](const std::string& pattern, const char* allow, std::initializer_list<const char*> served) {
    auto served_has = [&](const char* m) {
      for (const char* x : served)
        if (std::string(x) == m) return true;
      return false;
    };
    if (!served_has("GET")) s.Get(pattern, methodNotAllowed(allow));
    if (!served_has("POST")) s.Post(pattern, methodNotAllowed(allow));
    if (!served_has("PUT")) s.Put(pattern, methodNotAllowed(allow));
    if (!served_has("DELETE")) s.Delete(pattern, methodNotAllowed(allow));
    s.Patch(pattern, methodNotAllowed(allow));
  };

  auto alive = [](const httplib::Request&, httplib::Response& res) {
    res.set_content(R"({"status":"alive"})", "application/json");
  };
  s.Get("/livez", alive);
  s.Get("/healthz", alive);
  only("/livez", "GET", {"GET"});
  only("/healthz", "GET", {"GET"});
  s.Get("/readyz", [this](const httplib::Request& req, httplib::Response& res) {
    if (ready_) {
      res.set_content(R"({"status":"ready"})", "application/json");
    } else {
      sendProblem(res, req, {ProblemKind::ShuttingDown, "not ready", {}});
    }
  });
  only("/readyz", "GET", {"GET"});
  s.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    metrics_.setInFlight(pool_.running(), pool_.queued());
    res.set_content(metrics_.render(maps_.counters()), "text/plain; version=0.0.4; charset=utf-8");
  });
  only("/metrics", "GET", {"GET"});
  s.Get("/v1/info", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(infoJson(), "application/json");
  });
  only("/v1/info", "GET", {"GET"});

  s.Post("/v1/plan", [this](const httplib::Request& req, httplib::Response& res) {
    handlePlan(req, res, [](const PlanQuery& query, const World&, const PlanResult& result, const PlanMapInfo& map,
                            double plan_ms, httplib::Response& out) {
      out.status = 200;
      out.set_content(planResponseJson(result, query.tree, map, plan_ms), "application/json");
    });
  });
  only("/v1/plan", "POST", {"POST"});
  registerViewerRoutes(s, maps_, [this](const httplib::Request& req, httplib::Response& res,
                                        const PlanAnswer& answer) { handlePlan(req, res, answer); });

  s.Get("/v1/maps", [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& m : maps_.list()) list.push_back(listingJson(m));
    sendJson(res, 200, {{"maps", list}});
  });
  only("/v1/maps", "GET", {"GET"});

  const std::string map_path = R"(/v1/maps/([^/]+))";
  auto badId = [](const httplib::Request& req, httplib::Response& res, const std::string& id) {
    sendProblem(res, req, {ProblemKind::BadParameter,
                           "'" + id + "' is not a map id (^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$)", {{"", "bad map id"}}});
  };
  s.Get(map_path, [this, badId](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    if (!validMapId(id)) return badId(req, res, id);
    try {
      sendJson(res, 200, listingJson(maps_.describe(id)));
    } catch (const MapNotFound& e) {
      sendProblem(res, req, {ProblemKind::NotFound, e.what(), {}});
    } catch (const MapUnreadable& e) {
      sendProblem(res, req, {ProblemKind::Unprocessable, e.what(), {}});
    }
  });
  s.Delete(map_path, [this, badId](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    if (!validMapId(id)) return badId(req, res, id);
    try {
      maps_.remove(id);
      res.status = 204;
    } catch (const MapNotFound& e) {
      sendProblem(res, req, {ProblemKind::NotFound, e.what(), {}});
    }
  });
  s.Put(map_path, [this, badId](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    if (!validMapId(id)) return badId(req, res, id);
    const bool existed = maps_.exists(id);
    std::shared_ptr<const LoadedMap> stored;
    try {
      if (req.get_param_value("format") == "bt") {
        if (!mediaTypeIs(req, "application/octet-stream"))
          return sendProblem(res, req, {ProblemKind::UnsupportedMediaType,
                                        "?format=bt takes application/octet-stream", {}});
        stored = maps_.putOctoMap(id, req.body);
      } else if (mediaTypeIs(req, "application/json")) {
        nlohmann::json doc;
        if (auto p = parseJsonBody(req.body, doc)) return sendProblem(res, req, *p);
        auto errors = validator_.validate("map-upload.schema.json", doc);
        if (!errors.empty()) {
          Problem p{ProblemKind::SchemaViolation, "at '" + errors.front().pointer + "': " + errors.front().message,
                    std::move(errors)};
          return sendProblem(res, req, p);
        }
        GridInfo info;
        info.resolution = doc["resolution"].get<double>();
        info.width = doc["width"].get<int>();
        info.height = doc["height"].get<int>();
        info.origin = {doc["origin"]["x"].get<double>(), doc["origin"]["y"].get<double>(),
                       doc["origin"]["theta"].get<double>()};
        const auto& data = doc["data"];
        const auto expected = static_cast<std::size_t>(info.width) * static_cast<std::size_t>(info.height);
        if (data.size() != expected)
          return sendProblem(res, req, {ProblemKind::Unprocessable,
                                        "data has " + std::to_string(data.size()) + " values; width * height is " +
                                            std::to_string(expected),
                                        {{"/data", "length must be width * height"}}});
        if (!std::isfinite(info.resolution) || !std::isfinite(info.origin.x) || !std::isfinite(info.origin.y) ||
            !std::isfinite(info.origin.theta))
          return sendProblem(res, req, {ProblemKind::Unprocessable, "number is not finite", {{"/origin", "not finite"}}});
        std::vector<std::int8_t> values(expected);
        for (std::size_t i = 0; i < expected; ++i) values[i] = static_cast<std::int8_t>(data[i].get<int>());
        try {
          stored = maps_.putGrid(id, OccupancyGrid::fromOccupancyValues(info, values));
        } catch (const std::invalid_argument& e) {
          return sendProblem(res, req, {ProblemKind::Unprocessable, e.what(), {{"", e.what()}}});
        }
      } else {
        const bool png = mediaTypeIs(req, "image/png");
        const bool pgm = mediaTypeIs(req, "image/x-portable-graymap") || mediaTypeIs(req, "image/x-portable-anymap");
        if (!png && !pgm)
          return sendProblem(res, req, {ProblemKind::UnsupportedMediaType,
                                        "PUT /v1/maps/{id} takes application/json (OccupancyGrid), image/png or "
                                        "image/x-portable-graymap (with ?resolution=&origin_x=&origin_y=), or "
                                        "application/octet-stream with ?format=bt", {}});
        Problem bad{ProblemKind::BadParameter, "", {}};
        const auto resolution = numberParam(req, "resolution", std::nullopt, bad);
        const auto ox = numberParam(req, "origin_x", 0.0, bad);
        const auto oy = numberParam(req, "origin_y", 0.0, bad);
        const auto oth = numberParam(req, "origin_theta", 0.0, bad);
        const auto occ = numberParam(req, "occupied_thresh", 0.65, bad);
        const auto fre = numberParam(req, "free_thresh", 0.196, bad);
        const auto neg = numberParam(req, "negate", 0.0, bad);
        if (resolution && !(*resolution > 0)) bad.errors.push_back({"", "query parameter 'resolution' must be > 0"});
        if (!bad.errors.empty()) {
          bad.detail = bad.errors.front().message;
          return sendProblem(res, req, bad);
        }
        stored = maps_.putImage(id, req.body, png ? "png" : "pgm", *resolution, {*ox, *oy, *oth}, *neg != 0.0, *occ,
                                *fre);
      }
    } catch (const MapUnreadable& e) {
      return sendProblem(res, req, {ProblemKind::Unprocessable, e.what(), {{"", e.what()}}});
    }
    res.set_header("Location", "/v1/maps/" + id);
    sendJson(res, existed ? 200 : 201, loadedJson(*stored));
  });
  s.Post(map_path, methodNotAllowed("GET, PUT, DELETE"));
  s.Patch(map_path, methodNotAllowed("GET, PUT, DELETE"));
}

void Service::handlePlan(const httplib::Request& req, httplib::Response& res, const PlanAnswer& answer) {
  if (!mediaTypeIs(req, "application/json"))
    return sendProblem(res, req, {ProblemKind::UnsupportedMediaType,
                                  "POST /v1/plan takes application/json, not '" +
                                      req.get_header_value("Content-Type") + "'", {}});
  const auto received = Clock::now();
  PlanQuery query;
  if (auto p = decodePlanRequest(req.body, validator_, config_.max_expansions, query)) return sendProblem(res, req, *p);

  static const FreeSpace free_space;
  const World* world = &free_space;
  std::shared_ptr<const LoadedMap> map;  // keeps the map alive for this plan even if evicted meanwhile
  PlanMapInfo map_info;
  if (query.map_id) {
    try {
      auto lookup = maps_.get(*query.map_id);
      map = std::move(lookup.map);
      map_info = {map->id, map->version, lookup.hit ? "hit" : "miss"};
      world = map->world.get();
    } catch (const MapNotFound& e) {
      return sendProblem(res, req, {ProblemKind::NotFound, e.what(), {{"/map/id", "no such map"}}});
    } catch (const MapUnreadable& e) {
      return sendProblem(res, req, {ProblemKind::Unprocessable, e.what(), {{"/map/id", "the map cannot be loaded"}}});
    }
  }

  const auto decoded = Clock::now();
  PlannerPool::Slot* slot = pool_.acquire();
  if (slot == nullptr) {
    metrics_.countRejected();
    res.set_header("Retry-After", "1");
    return sendProblem(res, req, {ProblemKind::Overloaded,
                                  "all " + std::to_string(pool_.planners()) + " planners are busy and " +
                                      std::to_string(pool_.queueLimit()) + " plans are waiting; retry later", {}});
  }
  struct Release {
    PlannerPool& pool;
    PlannerPool::Slot* slot;
    ~Release() { pool.release(slot); }
  } release{pool_, slot};

  StopCondition stop;
  stop.max_expansions = query.expansions;
  const auto start = Clock::now();
  if (query.deadline_ms)
    stop.deadline = start + std::chrono::microseconds(static_cast<std::int64_t>(*query.deadline_ms * 1000.0));
  PlanStatus status;
  try {
    status = slot->planner.plan(query.request, *world, query.config, stop, slot->result);
  } catch (const std::invalid_argument& e) {
    return sendProblem(res, req, {ProblemKind::Unprocessable, e.what(), {{"/options", e.what()}}});
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  metrics_.observePlan(seconds, static_cast<int>(slot->result.tree.size()), toString(status));
  if (auto kind = problemFor(status))
    return sendProblem(res, req, {*kind, slot->result.reason, {{"", slot->result.reason}}});
  const auto planned = Clock::now();
  answer(query, *world, slot->result, map_info, seconds * 1e3, res);
  // Where the handler's time went (W3C Server-Timing, milliseconds): decode = parse + schema + checks (+ map
  // lookup), wait = queue, plan = planner, write = the answer (JSON; PNG for /v1/plan/render). The benchmark
  // reads it.
  auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
  char timing[160];
  std::snprintf(timing, sizeof timing, "decode;dur=%.3f, wait;dur=%.3f, plan;dur=%.3f, write;dur=%.3f",
                ms(decoded - received), ms(start - decoded), ms(planned - start), ms(Clock::now() - planned));
  res.set_header("Server-Timing", timing);
}

}  // namespace followahead::server
