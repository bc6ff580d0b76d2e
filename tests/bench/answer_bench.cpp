// fa-server's own work around a plan, without HTTP: decoding POST /v1/plan (parse, schema, checks) and
// writing the answer for the full tree of examples/requests/plan_house.json at 364 expansions (the plan the
// server benchmark times), against the plan itself. Run: build/tests/bench/fa_bench_answer
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "followahead/io/map_io.hpp"
#include "followahead/io/weights_io.hpp"
#include "followahead/mcts.hpp"
#include "followahead/server/plan_api.hpp"
#include "followahead/server/schema_validator.hpp"

namespace followahead {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Fixture {
  std::string body;  // plan_house.json with options {method mcts_drl, expansions 364, tree full}
  server::SchemaValidator validator;
  server::PlanQuery query;
  OccupancyGrid map = io::loadMapServerMap(FA_SOURCE_DIR "/examples/maps/aws_small_house.yaml");
  Planner planner{std::make_shared<const QNet>(
      io::parseWeightsJson(readFile(FA_SOURCE_DIR "/models/qnet-default.json")))};
  PlanResult result;

  Fixture() {
    nlohmann::json req = nlohmann::json::parse(readFile(FA_SOURCE_DIR "/examples/requests/plan_house.json"));
    req["options"] = {{"method", "mcts_drl"}, {"expansions", 364}, {"tree", "full"}};
    body = req.dump();
    if (server::decodePlanRequest(body, validator, 20000, query)) throw std::runtime_error("request refused");
    plan();
  }
  void plan() {
    StopCondition stop;
    stop.max_expansions = query.expansions;
    if (planner.plan(query.request, map, query.config, stop, result) != PlanStatus::Ok)
      throw std::runtime_error("no goal");
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_DecodePlanRequest(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    server::PlanQuery q;
    benchmark::DoNotOptimize(server::decodePlanRequest(f.body, f.validator, 20000, q));
    benchmark::DoNotOptimize(q.request.history.data());
  }
}

void BM_ParseJsonOnly(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    nlohmann::json doc;
    benchmark::DoNotOptimize(server::parseJsonBody(f.body, doc));
  }
}

void BM_SchemaOnly(benchmark::State& state) {
  Fixture& f = fixture();
  const nlohmann::json doc = nlohmann::json::parse(f.body);
  for (auto _ : state) benchmark::DoNotOptimize(f.validator.validate("plan-request.schema.json", doc));
}

void BM_PlanFullTree(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) f.plan();
  state.counters["nodes"] = static_cast<double>(f.result.tree.size());
}

void BM_WriteAnswerFullTree(benchmark::State& state) {
  Fixture& f = fixture();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string out =
        server::planResponseJson(f.result, server::TreeOutput::Full, {"aws_small_house", 1, "hit"}, 0.5);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

BENCHMARK(BM_DecodePlanRequest)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ParseJsonOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SchemaOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanFullTree)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WriteAnswerFullTree)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace followahead

BENCHMARK_MAIN();
