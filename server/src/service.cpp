#include "followahead/server/service.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include <spdlog/spdlog.h>

#include "followahead/api/codec.hpp"
#include "followahead/io/weights_io.hpp"
#include "routes/routes.hpp"
#include "transport.hpp"

namespace fs = std::filesystem;

namespace followahead::server {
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

WriteAuth authFrom(const ServerConfig& config) {
  try {
    return WriteAuth(config);
  } catch (const std::runtime_error& e) {
    throw StartupError(e.what());
  }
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

// Metrics labels stay bounded: an unknown method is "other", as an unknown path is.
const std::string& methodLabel(const std::string& method) {
  static const std::string known[] = {"GET", "POST", "PUT", "DELETE", "PATCH", "HEAD", "OPTIONS"};
  static const std::string other = "other";
  for (const auto& k : known)
    if (method == k) return k;
  return other;
}

// The process may hold max_connections sockets plus its files: raise the soft descriptor limit to the hard
// one, and serve no more connections than it allows.
int connectionCap(int wanted) {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0) return wanted;
  if (limit.rlim_cur < limit.rlim_max) {
    rlimit raised = limit;
    raised.rlim_cur = limit.rlim_max;
    if (::setrlimit(RLIMIT_NOFILE, &raised) == 0) limit = raised;
  }
  const auto room = static_cast<long long>(limit.rlim_cur) - 128;  // maps, logs, the listener, the planners
  if (room < wanted) {
    spdlog::warn("max-connections {} above what the file-descriptor limit {} allows: {}", wanted,
                 static_cast<long long>(limit.rlim_cur), std::max(16LL, room));
    return static_cast<int>(std::max(16LL, room));
  }
  return wanted;
}

std::chrono::milliseconds ms(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
}

}  // namespace

ServiceState::ServiceState(ServerConfig c)
    : config((c.validate(), std::move(c))),
      qnet(loadWeights(config.weights, weights_sha256)),
      lead_qnet(config.lead_weights.empty() ? nullptr
                                            : loadWeights(config.lead_weights, lead_weights_sha256)),
      maps(config.maps, config.map_cache_mb * 1024 * 1024, config.max_map_pixels),
      auth(authFrom(config)) {
  std::error_code ec;
  if (!fs::is_directory(config.maps, ec))
    throw StartupError("maps folder " + config.maps.string() + " does not exist");
  for (int i = 0; i < config.effectiveThreads(); ++i)
    planners.push_back(std::make_unique<PlannerSlot>(qnet, lead_qnet));
}

/// The transport's application: request ids, routing, the write credential, where each route runs, problems
/// as problem+json, metrics and the access log. Its callbacks run on the I/O threads and never block.
class Dispatcher final : public HttpHandler {
 public:
  Dispatcher(ServiceState& state, const Router& router, WorkPool& planners, WorkPool& maps)
      : s_(state), router_(router), planners_(planners), maps_(maps) {}

  std::optional<Response> onHeaders(Request& request) override {
    const std::string* given = request.header("x-request-id");
    request.request_id = given && usableRequestId(*given) ? *given : newRequestId(++counter_);
    const Router::Match m = router_.match(request.method, request.path);
    request.route = m.label;
    if (m.route != nullptr && m.route->writes) {
      if (auto problem = s_.auth.check(request)) return problemAnswer(*problem, request);
    }
    return std::nullopt;
  }

  void onRequest(Request request, std::function<void(Response)> reply) override {
    const Router::Match m = router_.match(request.method, request.path);
    if (m.route == nullptr) {
      Problem p{ProblemKind::NotFound, "no route " + request.method + " " + request.path, {}, {}};
      if (!m.allow.empty()) {
        p = {ProblemKind::MethodNotAllowed,
             request.method + " is not allowed here; use " + m.allow,
             {},
             {{"Allow", m.allow}}};
      }
      return reply(problemAnswer(p, request));
    }
    request.params = m.params;
    const Route& route = *m.route;
    switch (route.work) {
      case Work::Inline: {
        RouteContext ctx{nullptr, Clock::now()};
        return reply(run(route, request, ctx));
      }
      case Work::Maps: {
        // Shared with the task: a refused task is dropped, and the 503 below still needs the request.
        auto shared = std::make_shared<Request>(std::move(request));
        auto task = [this, &route, shared, reply](int) -> WorkPool::Then {
          RouteContext ctx{nullptr, Clock::now()};
          return [reply, response = run(route, *shared, ctx)]() mutable { reply(std::move(response)); };
        };
        if (!maps_.tryPost(std::move(task)))
          reply(problemAnswer(
              {ProblemKind::Overloaded, "too many map requests in flight; retry later", {}, {}}, *shared));
        return;
      }
      case Work::Planner: {
        auto shared = std::make_shared<Request>(std::move(request));
        auto task = [this, &route, shared, reply](int worker) -> WorkPool::Then {
          RouteContext ctx{s_.planners.at(static_cast<std::size_t>(worker)).get(), Clock::now()};
          return [reply, response = run(route, *shared, ctx)]() mutable { reply(std::move(response)); };
        };
        if (!planners_.tryPost(std::move(task))) {
          s_.metrics.countRejected();
          reply(problemAnswer({ProblemKind::Overloaded,
                               "all " + std::to_string(planners_.threads()) + " planners are busy and " +
                                   std::to_string(planners_.queueLimit()) + " plans are waiting; retry later",
                               {},
                               {}},
                              *shared));
        }
        return;
      }
    }
  }

  Response transportProblem(TransportProblem problem, const Request& request) override {
    Request r = request;
    if (r.request_id.empty()) r.request_id = newRequestId(++counter_);
    const TransportLimits& l = limits();
    Problem p;
    switch (problem) {
      case TransportProblem::Timeout:
        p = {ProblemKind::RequestTimeout,
             "the request did not arrive within " + std::to_string(l.read_deadline.count() / 1000.0) +
                 " s + 1 s per " + std::to_string(l.min_rate / 1024) + " KiB received",
             {},
             {}};
        break;
      case TransportProblem::HeadersTooLarge:
        p = {ProblemKind::HeadersTooLarge,
             "the request's headers exceed " + std::to_string(l.max_header_bytes) + " bytes",
             {},
             {}};
        break;
      case TransportProblem::BodyTooLarge:
        p = {ProblemKind::PayloadTooLarge,
             "the body is larger than this server's limit of " + std::to_string(s_.config.max_body_kb) +
                 " KiB",
             {},
             {}};
        break;
      case TransportProblem::Malformed:
        p = {ProblemKind::MalformedRequest, "the HTTP request is malformed", {}, {}};
        break;
      case TransportProblem::TooManyConnections:
        p = {ProblemKind::TooManyConnections,
             "the server holds its maximum of " + std::to_string(l.max_connections) +
                 " connections; retry later",
             {},
             {}};
        break;
    }
    return problemAnswer(p, r);
  }

  void onAnswered(const Request& request, int status, std::size_t bytes, Clock::duration took) override {
    const double seconds = std::chrono::duration<double>(took).count();
    s_.metrics.countRequest(methodLabel(request.method), request.route.empty() ? "other" : request.route,
                            status, seconds);
    if (s_.config.access_log)
      spdlog::info("{} {} {} {} {}B {:.3f}ms id={}", request.remote, request.method, request.path, status,
                   bytes, seconds * 1e3, request.request_id);
  }

  void onConnections(std::size_t open) override { s_.metrics.setConnections(open); }

  void setLimits(const TransportLimits& limits) { limits_ = limits; }

 private:
  const TransportLimits& limits() const { return limits_; }

  // Runs a route; whatever it throws becomes its problem answer (problemFor, the one error map).
  Response run(const Route& route, const Request& request, RouteContext& ctx) {
    Response r;
    try {
      r = route.handler(request, ctx);
    } catch (...) {
      const Problem p = problemFor(std::current_exception());
      if (p.kind == ProblemKind::Internal)
        spdlog::error("unhandled exception in {} {}: {}", request.method, request.path, p.detail);
      return problemAnswer(p, request);
    }
    r.header("X-Request-ID", request.request_id);
    return r;
  }

  Response problemAnswer(const Problem& p, const Request& request) const {
    Response r{httpStatus(p.kind), "application/problem+json",
               api::problemJson(toApi(p, request.path, request.request_id)), p.headers, false};
    r.header("X-Request-ID", request.request_id);
    if (httpStatus(p.kind) == 503) r.header("Retry-After", "1");
    return r;
  }

  ServiceState& s_;
  const Router& router_;
  WorkPool& planners_;
  WorkPool& maps_;
  TransportLimits limits_;
  std::atomic<std::uint64_t> counter_{0};
};

Service::Service(ServerConfig config) : state_(std::make_unique<ServiceState>(std::move(config))) {
  ServiceState& s = *state_;
  const ServerConfig& c = s.config;
  for (const auto& line : s.maps.recovered()) spdlog::warn("maps folder: {}", line);
  routes::addOperationRoutes(router_, s);
  routes::addPlanRoutes(router_, s);
  routes::addMapRoutes(router_, s);
  routes::addViewerRoutes(router_, s);

  planner_pool_ = std::make_unique<WorkPool>(c.effectiveThreads(), c.effectiveQueue());
  // Map work is disk I/O (loads, listings, fsync'ed uploads): two threads keep one slow upload from holding
  // every read; beyond 64 waiting, 503.
  map_pool_ = std::make_unique<WorkPool>(2, 64);
  s.planner_load = [pool = planner_pool_.get()] { return std::make_pair(pool->running(), pool->queued()); };

  TransportLimits limits;
  limits.read_deadline = ms(c.read_deadline_s);
  limits.min_rate = static_cast<std::size_t>(c.read_min_rate_kib * 1024);
  limits.keep_alive = ms(c.keep_alive_s);
  limits.write_deadline = ms(c.read_deadline_s);
  limits.max_connections = static_cast<std::size_t>(connectionCap(c.max_connections));
  limits.max_body_bytes = c.max_body_kb * 1024;
  limits.drain_timeout = ms(c.drain_s);
  limits.io_threads = c.effectiveHttpThreads();
  dispatcher_ = std::make_unique<Dispatcher>(s, router_, *planner_pool_, *map_pool_);
  dispatcher_->setLimits(limits);
  std::optional<TlsFiles> tls;
  if (!c.tls_cert.empty()) tls = TlsFiles{c.tls_cert, c.tls_key};
  try {
    transport_ = std::make_unique<HttpTransport>(limits, *dispatcher_, tls);
  } catch (const std::runtime_error& e) {
    throw StartupError(e.what());
  }
}

Service::~Service() {
  // The transport first: it has drained (run() returned) or never ran; then the pools finish their queues.
  transport_.reset();
  map_pool_.reset();
  planner_pool_.reset();
}

int Service::bind() {
  try {
    port_ = transport_->bind(state_->config.host, state_->config.port);
  } catch (const std::runtime_error& e) {
    throw StartupError(std::string(e.what()) + " (address in use or not available)");
  }
  return port_;
}

bool Service::run() {
  if (port_ < 0) bind();
  const ServerConfig& c = state_->config;
  spdlog::info("{}", state_->auth.describe());
  state_->ready = true;
  spdlog::info("listening on {}://{}:{} (planners {}, queue {}, I/O threads {}, connections at most {})",
               transport_->tls() ? "https" : "http", c.host, port_, planner_pool_->threads(),
               planner_pool_->queueLimit(), c.effectiveHttpThreads(), c.max_connections);
  transport_->run();
  state_->ready = false;
  return true;
}

void Service::stop() {
  stopping_ = true;
  state_->ready = false;
  transport_->stop();
}

}  // namespace followahead::server
