// Simulator and frontier-planner micro-benchmarks (docs/BENCHMARKS.md, "Simulator").
//   build/bin/surveyor_bench_sim --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <memory>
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

// A square empty-ish building of side N: 4% clutter, walls around, the start in the middle.
Map cluttered_square(int side) {
  Map map;
  map.width = map.height = side;
  map.obstacle.assign(static_cast<std::size_t>(side * side), 0);
  map.building.assign(static_cast<std::size_t>(side * side), 1);
  std::mt19937 rng(3);
  for (int i = 0; i < side * side / 25; ++i) map.obstacle[rng() % map.obstacle.size()] = 1;
  for (int k = 0; k < side; ++k) {
    for (const int i : {k, (side - 1) * side + k, k * side, k * side + side - 1})
      map.obstacle[static_cast<std::size_t>(i)] = 1;
  }
  map.start = Cell{side / 2, side / 2};
  map.obstacle[static_cast<std::size_t>(map.index(side / 2, side / 2))] = 0;
  return map;
}

sim::EnvConfig open_ended() {
  sim::EnvConfig config;
  config.max_steps = 1'000'000;
  config.target_exposure = 1.0;
  return config;
}

// One decision of the cost-utility planner on the cluttered square of side N, half explored, by a planner
// that has not seen the state before (fresh per iteration, built outside the timing): the cost of a step
// from scratch, with no cache from earlier steps.
void BM_FrontierDecision(benchmark::State& state) {
  const Map map = cluttered_square(static_cast<int>(state.range(0)));
  sim::MappingEnv env(open_ended());
  env.reset(map);
  {
    planning::FrontierPlanner planner(planning::FrontierConfig{});
    while (env.exposure() < 0.5) {  // explore until about half the building is known
      const auto a = planner.act(planning::PlannerInput{env.knowledge(), env.agent(), env.rays()});
      if (!a) break;
      env.step(*a);
    }
  }
  for (auto _ : state) {
    state.PauseTiming();
    auto planner = std::make_unique<planning::FrontierPlanner>(planning::FrontierConfig{});
    state.ResumeTiming();
    benchmark::DoNotOptimize(planner->act(planning::PlannerInput{env.knowledge(), env.agent(), env.rays()}));
  }
  state.counters["cells"] = static_cast<double>(map.width) * map.height;
}
BENCHMARK(BM_FrontierDecision)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMicrosecond);

// One step of an episode on the cluttered square of side N (a decision, then the move), as eval and the
// training envs run it: the planner keeps what it may from the step before. The episode restarts (outside
// the timing) once 90% is known.
void BM_FrontierEpisodeStep(benchmark::State& state) {
  const Map map = cluttered_square(static_cast<int>(state.range(0)));
  sim::MappingEnv env(open_ended());
  env.reset(map);
  planning::FrontierPlanner planner(planning::FrontierConfig{});
  for (auto _ : state) {
    const auto a = planner.act(planning::PlannerInput{env.knowledge(), env.agent(), env.rays()});
    if (a) env.step(*a);
    if (!a || env.exposure() >= 0.9) {
      state.PauseTiming();
      env.reset(map);
      planner.reset();
      state.ResumeTiming();
    }
  }
  state.counters["cells"] = static_cast<double>(map.width) * map.height;
}
BENCHMARK(BM_FrontierEpisodeStep)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace surveyor

BENCHMARK_MAIN();
