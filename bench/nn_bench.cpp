// Throughput of the paper's two networks on common/nn (docs/BENCHMARKS.md, "NN"), as Google Benchmark
// rows: issue 3's table (Nature CNN forward at batch 1, PPO train step at batch 256, autoencoder train step
// at batch 32) and a few neighbours, each at an explicit thread count. The workloads are the ones
// `surveyor bench nn` runs (bench/nn_workloads.hpp); this binary adds Google Benchmark's repetitions and
// filters.
//
//   build/bin/surveyor_bench_nn --benchmark_min_time=3
//
// Counters: samples_per_s over wall time (Google Benchmark's items_per_second), samples_per_cpu_s over the
// process's CPU time (all threads; what a loaded machine cannot disturb much), cpu_util = CPU time / wall
// time (2.0 = both cores were ours), and gflops = 2 * multiply-adds per wall second (a train step counts 3
// forward passes' worth: forward, input gradients, weight gradients).
#include <benchmark/benchmark.h>

#include "bench/nn_workloads.hpp"

namespace surveyor {
namespace {

// Args: side, batch, threads.
void run(benchmark::State& state, bench::Net net, bench::Op op) {
  const auto workload = bench::make_workload({.net = net,
                                              .op = op,
                                              .side = static_cast<int>(state.range(0)),
                                              .batch = static_cast<int>(state.range(1)),
                                              .threads = static_cast<int>(state.range(2))});
  workload->step();  // warm-up: buffers are allocated on the first pass
  const bench::Stopwatch watch;
  for (auto _ : state) workload->step();
  const bench::Measurement m = watch.stop(*workload, state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(m.samples));
  state.counters["samples_per_cpu_s"] = m.samples_per_cpu_s();
  state.counters["cpu_util"] = m.cpu_util();
  state.counters["gflops"] = m.gflops();
}

void BM_ActorCriticForward(benchmark::State& state) { run(state, bench::Net::kActorCritic, bench::Op::kForward); }
void BM_ActorCriticTrainStep(benchmark::State& state) { run(state, bench::Net::kActorCritic, bench::Op::kTrainStep); }
void BM_MapPredictorForward(benchmark::State& state) { run(state, bench::Net::kMapPredictor, bench::Op::kForward); }
void BM_MapPredictorTrainStep(benchmark::State& state) { run(state, bench::Net::kMapPredictor, bench::Op::kTrainStep); }

BENCHMARK(BM_ActorCriticForward)
    ->ArgNames({"side", "batch", "threads"})
    ->Args({64, 1, 1})
    ->Args({64, 1, 2})
    ->Args({64, 64, 1})
    ->Args({64, 64, 2})
    ->Args({84, 1, 1})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_ActorCriticTrainStep)
    ->ArgNames({"side", "batch", "threads"})
    ->Args({64, 256, 1})
    ->Args({64, 256, 2})
    ->Args({84, 256, 1})
    ->Args({84, 256, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_MapPredictorForward)
    ->ArgNames({"side", "batch", "threads"})
    ->Args({64, 1, 1})
    ->Args({64, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_MapPredictorTrainStep)
    ->ArgNames({"side", "batch", "threads"})
    ->Args({64, 32, 1})
    ->Args({64, 32, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace surveyor

BENCHMARK_MAIN();
