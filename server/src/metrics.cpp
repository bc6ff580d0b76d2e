#include "followahead/server/metrics.hpp"

#include <sstream>

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

namespace followahead::server {
namespace {

const prometheus::Histogram::BucketBoundaries kPlanSeconds{0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05,
                                                           0.1,    0.2,   0.5,   1,     2,    5};
const prometheus::Histogram::BucketBoundaries kPlanNodes{10,   50,   100,   250,   500,  1000,
                                                         2500, 5000, 10000, 25000, 50000};
const prometheus::Histogram::BucketBoundaries kRequestSeconds{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                              0.1,    0.25,  0.5,    1,     2.5,  5,     10};

prometheus::MetricFamily family(const char* name, const char* help, prometheus::MetricType type,
                                double value) {
  prometheus::MetricFamily f;
  f.name = name;
  f.help = help;
  f.type = type;
  prometheus::ClientMetric m;
  if (type == prometheus::MetricType::Counter) {
    m.counter.value = value;
  } else {
    m.gauge.value = value;
  }
  f.metric.push_back(m);
  return f;
}

}  // namespace

Metrics::Metrics(const BuildInfo& build)
    : registry_(std::make_shared<prometheus::Registry>()),
      requests_(prometheus::BuildCounter()
                    .Name("followahead_http_requests_total")
                    .Help("HTTP requests answered, by method, route and status.")
                    .Register(*registry_)),
      request_seconds_(
          prometheus::BuildHistogram()
              .Name("followahead_http_request_duration_seconds")
              .Help("Time from a request's last byte to its answer's, by method and route (queue, "
                    "plan and write included).")
              .Register(*registry_)),
      plans_(prometheus::BuildCounter()
                 .Name("followahead_plans_total")
                 .Help("Plans run, by outcome.")
                 .Register(*registry_)),
      plan_seconds_(prometheus::BuildHistogram()
                        .Name("followahead_plan_duration_seconds")
                        .Help("Wall time of the planner per plan.")
                        .Register(*registry_)
                        .Add({}, kPlanSeconds)),
      plan_nodes_(prometheus::BuildHistogram()
                      .Name("followahead_plan_nodes")
                      .Help("Search tree nodes per plan.")
                      .Register(*registry_)
                      .Add({}, kPlanNodes)),
      rejected_(prometheus::BuildCounter()
                    .Name("followahead_plans_rejected_total")
                    .Help("Plans refused with 503 because the work queue was full.")
                    .Register(*registry_)
                    .Add({})),
      running_(prometheus::BuildGauge()
                   .Name("followahead_plans_running")
                   .Help("Plans running now.")
                   .Register(*registry_)
                   .Add({})),
      queued_(prometheus::BuildGauge()
                  .Name("followahead_plans_queued")
                  .Help("Plans waiting for a planner now.")
                  .Register(*registry_)
                  .Add({})),
      connections_(prometheus::BuildGauge()
                       .Name("followahead_http_connections")
                       .Help("Open HTTP connections (idle keep-alive ones included).")
                       .Register(*registry_)
                       .Add({})) {
  prometheus::BuildGauge()
      .Name("followahead_build_info")
      .Help("The running build: version, git revision, compiler, build type (always 1).")
      .Register(*registry_)
      .Add({{"version", build.version},
            {"revision", build.revision},
            {"compiler", build.compiler},
            {"build_type", build.build_type}})
      .Set(1);
}

Metrics::~Metrics() = default;

void Metrics::countRequest(const std::string& method, const std::string& route, int status, double seconds) {
  prometheus::Counter* counter = nullptr;
  prometheus::Histogram* histogram = nullptr;
  {
    std::lock_guard lock(mutex_);
    auto& c = request_counters_[{method, route, status}];
    if (c == nullptr)
      c = &requests_.Add({{"method", method}, {"route", route}, {"status", std::to_string(status)}});
    auto& h = request_histograms_[{method, route}];
    if (h == nullptr) h = &request_seconds_.Add({{"method", method}, {"route", route}}, kRequestSeconds);
    counter = c;
    histogram = h;
  }
  histogram->Observe(seconds);
  counter->Increment();
}

void Metrics::observePlan(double seconds, int nodes, const char* status) {
  plan_seconds_.Observe(seconds);
  plan_nodes_.Observe(nodes);
  prometheus::Counter* counter = nullptr;
  {
    std::lock_guard lock(mutex_);
    auto& c = plan_counters_[status];
    if (c == nullptr) c = &plans_.Add({{"status", status}});
    counter = c;
  }
  counter->Increment();
}

void Metrics::countRejected() { rejected_.Increment(); }

void Metrics::setInFlight(int running, int queued) {
  running_.Set(running);
  queued_.Set(queued);
}

void Metrics::setConnections(std::size_t open) { connections_.Set(static_cast<double>(open)); }

std::string Metrics::render(const MapCacheCounters& c) const {
  std::vector<prometheus::MetricFamily> families = registry_->Collect();
  using prometheus::MetricType;
  // The map cache keeps its own counters; they are exported as they are now.
  families.push_back(family("followahead_map_cache_hits_total", "Map lookups answered from the cache.",
                            MetricType::Counter, static_cast<double>(c.hits)));
  families.push_back(family("followahead_map_cache_misses_total", "Map lookups that had to wait for a load.",
                            MetricType::Counter, static_cast<double>(c.misses)));
  families.push_back(family("followahead_map_cache_evictions_total",
                            "Maps dropped to keep the cache in its byte budget.", MetricType::Counter,
                            static_cast<double>(c.evictions)));
  families.push_back(family("followahead_map_loads_total",
                            "Maps loaded from disk (first use, change on disk, upload).", MetricType::Counter,
                            static_cast<double>(c.loads)));
  families.push_back(family("followahead_map_load_failures_total",
                            "Map loads that failed (missing or broken files).", MetricType::Counter,
                            static_cast<double>(c.load_failures)));
  families.push_back(family("followahead_map_reloads_total",
                            "Cached maps reloaded because their files changed.", MetricType::Counter,
                            static_cast<double>(c.reloads)));
  families.push_back(family("followahead_map_cache_bytes", "Bytes held by the cached maps.",
                            MetricType::Gauge, static_cast<double>(c.bytes)));
  families.push_back(family("followahead_map_cache_entries", "Maps in the cache.", MetricType::Gauge,
                            static_cast<double>(c.entries)));
  std::ostringstream out;
  prometheus::TextSerializer().Serialize(out, families);
  return out.str();
}

}  // namespace followahead::server
