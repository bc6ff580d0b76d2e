// One plan on a real map (aws_small_house) at 100, 364 (the whole depth-6 tree) and 2000 expansions (depth
// 8). Counters: nodes per plan, ns of one core per node created. Run: build/tests/bench/fa_bench_plan
#include <algorithm>
#include <memory>
#include <random>
#include <stdexcept>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "followahead/io/map_io.hpp"
#include "followahead/io/weights_io.hpp"
#include "followahead/mcts.hpp"
#include "followahead/sim/scenario.hpp"

namespace followahead {
namespace {

// A fixed random MLP of the given hidden width and depth; only its cost matters here, not its policy (the
// trained weights come from planner/train).
std::shared_ptr<const QNet> benchNet(ObservationKind kind, std::vector<int> hidden) {
  std::mt19937 rng(9);
  std::normal_distribution<float> n(0.0f, 0.3f);
  QNetWeights w;
  w.observation = kind;
  w.action_turns = {-std::numbers::pi / 4, 0.0, std::numbers::pi / 4};
  int inputs = observationSize(kind);
  hidden.push_back(3);
  for (std::size_t l = 0; l < hidden.size(); ++l) {
    DenseLayer d;
    d.weight.resize(hidden[l], inputs);
    for (Eigen::Index i = 0; i < d.weight.size(); ++i) {
      d.weight.data()[i] = n(rng);
    }
    d.bias = Eigen::VectorXf::Zero(hidden[l]);
    d.activation = l + 1 == hidden.size() ? Activation::Identity : Activation::Tanh;
    w.layers.push_back(d);
    inputs = hidden[l];
  }
  return std::make_shared<const QNet>(w);
}

struct Scene {
  OccupancyGrid map;
  PlanRequest request;
};

// The person in the first open spot of the house (1.2 m clearance), walking +x at 0.6 m/s; the robot 1.5 m
// ahead of it, facing the same way.
const Scene& scene() {
  static const Scene s = [] {
    Scene sc{io::loadMapServerMap(FA_SOURCE_DIR "/examples/maps/aws_small_house.yaml"), {}};
    const GridInfo& info = sc.map.info();
    for (int cy = 0; cy < info.height; ++cy) {
      for (int cx = 0; cx < info.width; ++cx) {
        const Eigen::Vector2d c = sc.map.cellCenter(cx, cy);
        if (sc.map.clearance(c.x(), c.y()) >= 1.2 && sc.map.clearance(c.x() + 1.5, c.y()) >= 1.2 &&
            sc.map.clearance(c.x() + 3.3, c.y()) >= 0.6) {
          sc.request.robot = {c.x() + 1.5, c.y(), 0.0};
          for (int i = 0; i <= 8; ++i) {
            const double t = 0.25 * i;
            sc.request.history.push_back({t, c.x() - 1.2 + 0.6 * t, c.y(), std::nullopt});
          }
          return sc;
        }
      }
    }
    throw std::runtime_error("no open spot in the map");
  }();
  return s;
}

void runPlan(benchmark::State& state, SearchMethod method, const std::shared_ptr<const QNet>& net,
             bool free_space = false) {
  const Scene& sc = scene();
  static const FreeSpace open;
  const World& world = free_space ? static_cast<const World&>(open) : sc.map;
  SearchConfig config;
  config.method = method;
  config.max_depth = static_cast<int>(state.range(1));
  StopCondition stop;
  stop.max_expansions = static_cast<int>(state.range(0));
  Planner planner(net);
  PlanResult result;
  planner.plan(sc.request, world, config, stop, result);  // warm: reserves the pool once
  if (result.status != PlanStatus::Ok) {
    state.SkipWithError("the plan found no goal");
    return;
  }
  double nodes = 0;
  for (auto _ : state) {
    planner.plan(sc.request, world, config, stop, result);
    benchmark::DoNotOptimize(result.goal);
    nodes += result.stats.nodes;
  }
  state.counters["nodes"] = result.stats.nodes;
  state.counters["expansions"] = result.stats.expansions;
  state.counters["collisions"] = result.stats.collisions;
  state.counters["occlusions"] = result.stats.occlusions;
  state.counters["ns_per_node"] =
      benchmark::Counter(nodes * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_PlanMctsDrl_64x64(benchmark::State& state) {
  static const auto net = benchNet(ObservationKind::RobotFramePoseSinCos, {64, 64});
  runPlan(state, SearchMethod::MctsDrl, net);
}

void BM_PlanMctsDrl_16(benchmark::State& state) {
  static const auto net = benchNet(ObservationKind::RobotFramePose, {16});
  runPlan(state, SearchMethod::MctsDrl, net);
}

// The same plan without a map: the search and the net alone.
void BM_PlanMctsDrl_64x64_FreeSpace(benchmark::State& state) {
  static const auto net = benchNet(ObservationKind::RobotFramePoseSinCos, {64, 64});
  runPlan(state, SearchMethod::MctsDrl, net, true);
}

void BM_PlanMcts_Rollouts(benchmark::State& state) { runPlan(state, SearchMethod::Mcts, nullptr); }

void budgets(benchmark::internal::Benchmark* b) {
  b->ArgNames({"expansions", "depth"})
      ->Args({100, 6})
      ->Args({364, 6})
      ->Args({2000, 8})
      ->Unit(benchmark::kMicrosecond);
}

// Lead, the service's default, as the closed-loop suite has it plan: on each bundled map, states taken from
// the suite's walks of that map (the person every 2.5 s along the walk, observed at 10 Hz for 3 s with 0.05 m
// of noise; the robot 1.5 m ahead of the person, or 1 m or standing beside it where that is in an obstacle),
// planned in turn. CPU time per plan, the trained lead net as the leaf value.
struct LeadStates {
  std::shared_ptr<const World> world;
  std::vector<PlanRequest> requests;
};

const LeadStates& leadStates(const std::string& map) {
  static std::map<std::string, LeadStates> cache;
  auto it = cache.find(map);
  if (it != cache.end()) return it->second;
  LeadStates st;
  const std::filesystem::path dir = FA_SOURCE_DIR "/examples/scenarios/real";
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind(map, 0) != 0) continue;
    const sim::Scenario sc = sim::loadScenario(entry.path());
    if (!st.world) st.world = sim::loadWorld(sc);
    for (double t = 3.0; t < sc.person.duration(); t += 2.5) {
      const TimedPose p = sc.person.poseAt(t);
      PlanRequest req;
      for (double ahead : {1.5, 1.0, 0.0}) {
        const double side = ahead == 0.0 ? 1.0 : 0.0;
        req.robot = {p.x + ahead * std::cos(p.theta) - side * std::sin(p.theta),
                     p.y + ahead * std::sin(p.theta) + side * std::cos(p.theta), p.theta};
        if (st.world->exactClearance(req.robot.x, req.robot.y, 0.3) >= 0.3) break;
      }
      for (int i = 30; i >= 0; --i) {
        const TimedPose q = sc.person.poseAt(t - 0.1 * i);
        req.history.push_back({t - 0.1 * i, q.x + noise(rng), q.y + noise(rng), std::nullopt});
      }
      req.now = t;
      st.requests.push_back(req);
    }
  }
  return cache.emplace(map, std::move(st)).first->second;
}

// Three earlier defaults beside today's, in the same run: `Eq1` the default of stop 18 (`lead_eq1` in the
// report: goals driven to once, eq. 1 at the predicted point), `Blind` the default of stop 22 (`lead_blind`:
// paths over the map alone, through the person's body), and `Stop34` the default until stop 34
// (`lead_stop34`: the leaf value counted in full near obstacles too).
enum class LeadVariant { Today, Eq1, Stop34, Blind };

void BM_PlanLead(benchmark::State& state, const std::string& map, LeadVariant variant = LeadVariant::Today) {
  static const auto net =
      std::make_shared<const QNet>(io::readWeightsFile(FA_SOURCE_DIR "/models/qnet-lead.json"));
  const LeadStates& st = leadStates(map);
  if (st.requests.empty()) {
    state.SkipWithError("no walks on this map");
    return;
  }
  SearchConfig config = SearchConfig::lead();
  config.robot_radius = 0.25;
  config.safety_margin = 0.15;
  if (variant != LeadVariant::Today) config.leaf_near_obstacles = 1.0;
  if (variant == LeadVariant::Blind || variant == LeadVariant::Eq1) {
    config.formation_tail = false;
    config.heading_hold = 0.0;
  }
  if (variant == LeadVariant::Blind || variant == LeadVariant::Eq1) config.person_radius = 0.0;
  if (variant == LeadVariant::Eq1) {
    config.keep_pace = false;
    config.person_spread = config.person_spread_rate = 0.0;
    config.reward_floor = -1.0;
  }
  StopCondition stop;
  Planner planner(nullptr, net);
  PlanResult result;
  for (const PlanRequest& r : st.requests) planner.plan(r, *st.world, config, stop, result);  // warm
  std::size_t i = 0;
  double nodes = 0, plans = 0;
  for (auto _ : state) {
    planner.plan(st.requests[i], *st.world, config, stop, result);
    benchmark::DoNotOptimize(result.goal);
    nodes += result.stats.nodes;
    plans += 1;
    i = (i + 1) % st.requests.size();
  }
  state.counters["states"] = static_cast<double>(st.requests.size());
  state.counters["nodes"] = plans > 0 ? nodes / plans : 0;
}

BENCHMARK_CAPTURE(BM_PlanLead, willow_garage, std::string("willow"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_small_house, std::string("house"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_bookstore, std::string("bookstore"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_small_warehouse, std::string("warehouse"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, turtlebot3_world, std::string("tb3"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, willow_garage_eq1, std::string("willow"), LeadVariant::Eq1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_small_house_eq1, std::string("house"), LeadVariant::Eq1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_bookstore_eq1, std::string("bookstore"), LeadVariant::Eq1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_small_warehouse_eq1, std::string("warehouse"), LeadVariant::Eq1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, turtlebot3_world_eq1, std::string("tb3"), LeadVariant::Eq1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, willow_garage_stop34, std::string("willow"), LeadVariant::Stop34)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_small_house_stop34, std::string("house"), LeadVariant::Stop34)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_bookstore_stop34, std::string("bookstore"), LeadVariant::Stop34)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_small_warehouse_stop34, std::string("warehouse"), LeadVariant::Stop34)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, turtlebot3_world_stop34, std::string("tb3"), LeadVariant::Stop34)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, willow_garage_blind, std::string("willow"), LeadVariant::Blind)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_small_house_blind, std::string("house"), LeadVariant::Blind)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_bookstore_blind, std::string("bookstore"), LeadVariant::Blind)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, aws_small_warehouse_blind, std::string("warehouse"), LeadVariant::Blind)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLead, turtlebot3_world_blind, std::string("tb3"), LeadVariant::Blind)
    ->Unit(benchmark::kMicrosecond);

// Lead among other people (fa-sim's crowd family, `lead`): on each of the 12 tracks every 2.5 s, the person
// observed as above, the robot 1.5 m ahead, and everyone else of the scene within 8 m of the robot (the
// tracker's range) as the request's people, with their displacement over the last 0.5 s as their velocity;
// planned in free space. `_no_people` plans the same states without them, in the same run.
struct CrowdStates {
  std::vector<PlanRequest> requests;
  double people = 0.0;  // per state, mean
};

const CrowdStates& crowdStates() {
  static const CrowdStates states = [] {
    CrowdStates st;
    const std::filesystem::path dir = FA_SOURCE_DIR "/examples/scenarios/real";
    std::mt19937_64 rng(1);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().filename().string().find("_crowd.yaml") != std::string::npos)
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::size_t people = 0;
    for (const auto& file : files) {
      const sim::Scenario sc = sim::loadScenario(file);
      for (double t = 3.0; t < sc.person.duration(); t += 2.5) {
        const TimedPose p = sc.person.poseAt(t);
        PlanRequest req;
        req.robot = {p.x + 1.5 * std::cos(p.theta), p.y + 1.5 * std::sin(p.theta), p.theta};
        for (int i = 30; i >= 0; --i) {
          const TimedPose q = sc.person.poseAt(t - 0.1 * i);
          req.history.push_back({t - 0.1 * i, q.x + noise(rng), q.y + noise(rng), std::nullopt});
        }
        req.now = t;
        double x = 0.0, y = 0.0, x0 = 0.0, y0 = 0.0;
        for (const sim::CrowdWalker& w : sc.crowd) {
          if (!w.at(t, x, y) || std::hypot(x - req.robot.x, y - req.robot.y) > 8.0) continue;
          const bool moved = w.at(t - 0.5, x0, y0);
          req.people.push_back({x + noise(rng), y + noise(rng), 0.25, moved ? (x - x0) / 0.5 : 0.0,
                                moved ? (y - y0) / 0.5 : 0.0});
        }
        people += req.people.size();
        st.requests.push_back(std::move(req));
      }
    }
    st.people = st.requests.empty() ? 0.0 : static_cast<double>(people) / st.requests.size();
    return st;
  }();
  return states;
}

void BM_PlanLeadCrowd(benchmark::State& state, bool people) {
  static const auto net =
      std::make_shared<const QNet>(io::readWeightsFile(FA_SOURCE_DIR "/models/qnet-lead.json"));
  const CrowdStates& st = crowdStates();
  if (st.requests.empty()) {
    state.SkipWithError("no crowd walks");
    return;
  }
  std::vector<PlanRequest> requests = st.requests;
  if (!people)
    for (PlanRequest& r : requests) r.people.clear();
  SearchConfig config = SearchConfig::lead();
  config.robot_radius = 0.25;
  config.safety_margin = 0.15;
  StopCondition stop;
  Planner planner(nullptr, net);
  PlanResult result;
  const FreeSpace world;
  for (const PlanRequest& r : requests) planner.plan(r, world, config, stop, result);  // warm
  std::size_t i = 0;
  for (auto _ : state) {
    planner.plan(requests[i], world, config, stop, result);
    benchmark::DoNotOptimize(result.goal);
    i = (i + 1) % requests.size();
  }
  state.counters["states"] = static_cast<double>(requests.size());
  state.counters["people"] = people ? st.people : 0.0;
}

BENCHMARK_CAPTURE(BM_PlanLeadCrowd, crowd_tracks, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlanLeadCrowd, crowd_tracks_no_people, false)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_PlanMctsDrl_64x64)->Apply(budgets);
BENCHMARK(BM_PlanMctsDrl_16)->Apply(budgets);
BENCHMARK(BM_PlanMctsDrl_64x64_FreeSpace)->Apply(budgets);
BENCHMARK(BM_PlanMcts_Rollouts)->Apply(budgets);

}  // namespace
}  // namespace followahead

BENCHMARK_MAIN();
