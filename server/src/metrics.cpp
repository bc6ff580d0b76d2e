#include "followahead/server/metrics.hpp"

#include <cmath>
#include <cstdio>

namespace followahead::server {

Histogram::Histogram(std::vector<double> bounds) : bounds_(std::move(bounds)), counts_(bounds_.size() + 1) {}

void Histogram::observe(double value) {
  std::size_t i = 0;
  while (i < bounds_.size() && value > bounds_[i]) ++i;
  counts_[i].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  if (std::isfinite(value) && value > 0)
    sum_nanos_.fetch_add(static_cast<std::uint64_t>(std::llround(value * 1e9)), std::memory_order_relaxed);
}

namespace {
std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
}  // namespace

void Histogram::write(std::string& out, const std::string& name, const std::string& help) const {
  out += "# HELP " + name + " " + help + "\n# TYPE " + name + " histogram\n";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < bounds_.size(); ++i) {
    cumulative += counts_[i].load(std::memory_order_relaxed);
    out += name + "_bucket{le=\"" + fmt(bounds_[i]) + "\"} " + std::to_string(cumulative) + "\n";
  }
  cumulative += counts_.back().load(std::memory_order_relaxed);
  out += name + "_bucket{le=\"+Inf\"} " + std::to_string(cumulative) + "\n";
  out += name + "_sum " + fmt(static_cast<double>(sum_nanos_.load()) * 1e-9) + "\n";
  out += name + "_count " + std::to_string(cumulative) + "\n";
}

Metrics::Metrics()
    : plan_seconds_({0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5}),
      plan_nodes_({10, 50, 100, 250, 500, 1000, 2500, 5000, 10000, 25000, 50000}) {}

void Metrics::countRequest(const std::string& method, const std::string& route, int status) {
  std::lock_guard lock(mutex_);
  ++requests_[{method, route, std::to_string(status)}];
}

void Metrics::observePlan(double seconds, int nodes, const char* status) {
  plan_seconds_.observe(seconds);
  plan_nodes_.observe(nodes);
  std::lock_guard lock(mutex_);
  ++plans_[status];
}

void Metrics::countRejected() { rejected_.fetch_add(1, std::memory_order_relaxed); }

void Metrics::setInFlight(int running, int queued) {
  running_.store(running, std::memory_order_relaxed);
  queued_.store(queued, std::memory_order_relaxed);
}

std::string Metrics::render(const MapCacheCounters& c) const {
  std::string out;
  out.reserve(4096);
  out += "# HELP followahead_http_requests_total HTTP requests answered, by method, route and status.\n"
         "# TYPE followahead_http_requests_total counter\n";
  {
    std::lock_guard lock(mutex_);
    for (const auto& [key, n] : requests_)
      out += "followahead_http_requests_total{method=\"" + key[0] + "\",route=\"" + key[1] + "\",status=\"" +
             key[2] + "\"} " + std::to_string(n) + "\n";
    out += "# HELP followahead_plans_total Plans run, by outcome.\n# TYPE followahead_plans_total counter\n";
    for (const auto& [status, n] : plans_)
      out += "followahead_plans_total{status=\"" + status + "\"} " + std::to_string(n) + "\n";
  }
  plan_seconds_.write(out, "followahead_plan_duration_seconds", "Wall time of the planner per plan.");
  plan_nodes_.write(out, "followahead_plan_nodes", "Search tree nodes per plan.");
  auto counter = [&](const char* name, const char* help, std::uint64_t v) {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " counter\n" + name + " " +
           std::to_string(v) + "\n";
  };
  auto gauge = [&](const char* name, const char* help, double v) {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " gauge\n" + name + " " + fmt(v) + "\n";
  };
  counter("followahead_plans_rejected_total", "Plans refused with 503 because the work queue was full.",
          rejected_.load());
  gauge("followahead_plans_running", "Plans running now.", running_.load());
  gauge("followahead_plans_queued", "Plans waiting for a planner now.", queued_.load());
  counter("followahead_map_cache_hits_total", "Map lookups answered from the cache.", c.hits);
  counter("followahead_map_cache_misses_total", "Map lookups that had to wait for a load.", c.misses);
  counter("followahead_map_cache_evictions_total", "Maps dropped to keep the cache in its byte budget.",
          c.evictions);
  counter("followahead_map_loads_total", "Maps loaded from disk (first use, change on disk, upload).", c.loads);
  counter("followahead_map_load_failures_total", "Map loads that failed (missing or broken files).",
          c.load_failures);
  counter("followahead_map_reloads_total", "Cached maps reloaded because their files changed.", c.reloads);
  gauge("followahead_map_cache_bytes", "Bytes held by the cached maps.", static_cast<double>(c.bytes));
  gauge("followahead_map_cache_entries", "Maps in the cache.", static_cast<double>(c.entries));
  return out;
}

}  // namespace followahead::server
