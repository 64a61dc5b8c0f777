// Simulator and frontier-planner micro-benchmarks (docs/BENCHMARKS.md, "Simulator").
//   build/bin/surveyor_bench_sim --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "common/grid/moves.hpp"
#include "common/maps/generate.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/sim/mapping_env.hpp"
#include "common/sim/observation.hpp"

namespace surveyor {
namespace {

// One env step (random valid action, as a policy that never collides would take) plus the state
// encoding, on d1 maps; episodes restart on the next map when they end.
void BM_StepAndEncode(benchmark::State& state) {
  std::vector<Map> buildings;
  buildings.reserve(16);
  for (int i = 0; i < 16; ++i) buildings.push_back(maps::generate_map(maps::MapKind::kD1, 424242, i));
  sim::EnvConfig config;
  config.max_steps = 400;
  sim::MappingEnv env(config);
  sim::ObservationConfig oc;
  oc.window = static_cast<int>(state.range(0));
  oc.output = static_cast<int>(state.range(1));
  std::vector<std::uint8_t> obs(static_cast<std::size_t>(oc.pixels()));
  std::vector<std::uint8_t> scratch(static_cast<std::size_t>(oc.window * oc.window));
  std::mt19937 rng(1);
  std::size_t map_index = 0;
  env.reset(buildings[0]);
  for (auto _ : state) {
    int action = static_cast<int>(rng() % 8);
    for (int tries = 0; tries < 8 && !env.move_is_valid(action); ++tries) action = (action + 1) % 8;
    if (env.step(action).done) env.reset(buildings[++map_index % buildings.size()]);
    sim::encode_observation(env.knowledge(), env.agent(), oc, obs, scratch);
    benchmark::DoNotOptimize(obs.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StepAndEncode)->Args({64, 64})->Args({128, 64})->Args({128, 128})->Unit(benchmark::kNanosecond);

// One decision of the cost-utility planner in a square empty-ish building of side N, half explored.
void BM_FrontierDecision(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  Map map;
  map.width = map.height = side;
  map.obstacle.assign(static_cast<std::size_t>(side * side), 0);
  map.building.assign(static_cast<std::size_t>(side * side), 1);
  std::mt19937 rng(3);
  for (int i = 0; i < side * side / 25; ++i) map.obstacle[rng() % map.obstacle.size()] = 1;  // 4% clutter
  for (int k = 0; k < side; ++k) {
    for (const int i : {k, (side - 1) * side + k, k * side, k * side + side - 1})
      map.obstacle[static_cast<std::size_t>(i)] = 1;
  }
  map.start = Cell{side / 2, side / 2};
  map.obstacle[static_cast<std::size_t>(map.index(side / 2, side / 2))] = 0;
  sim::EnvConfig config;
  config.max_steps = 1'000'000;
  config.target_exposure = 1.0;
  sim::MappingEnv env(config);
  env.reset(map);
  planning::FrontierPlanner planner(planning::FrontierConfig{});
  // Explore until about half the building is known, then time decisions at that state.
  while (env.exposure() < 0.5) {
    const auto a = planner.act(planning::PlannerInput{env.knowledge(), env.agent(), env.rays()});
    if (!a) break;
    env.step(*a);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner.act(planning::PlannerInput{env.knowledge(), env.agent(), env.rays()}));
  }
  state.counters["cells"] = side * side;
}
BENCHMARK(BM_FrontierDecision)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace surveyor

BENCHMARK_MAIN();
