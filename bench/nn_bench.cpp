// Throughput of the paper's two networks on common/nn (docs/BENCHMARKS.md, "NN"): the rows of issue 3's
// table (Nature CNN forward at batch 1, PPO train step at batch 256, autoencoder train step at batch 32)
// and a few neighbours, each at an explicit thread count.
//
//   build/bin/surveyor_bench_nn --benchmark_min_time=3
//
// Counters: samples_per_s over wall time (Google Benchmark's items_per_second), samples_per_cpu_s over the
// process's CPU time (all threads; what a loaded machine cannot disturb much), cpu_util = CPU time / wall
// time (2.0 = both cores were ours), and gflops = 2 * multiply-adds per wall second (a train step counts 3
// forward passes' worth: forward, input gradients, weight gradients).
#include <benchmark/benchmark.h>

#include <ctime>
#include <vector>

#include "common/models/actor_critic.hpp"
#include "common/models/map_predictor.hpp"
#include "common/nn/losses/bce.hpp"
#include "common/nn/losses/ppo_loss.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/optim/grad_clip.hpp"
#include "common/nn/rng.hpp"

namespace surveyor {
namespace {

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wall_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Runs `step` (one batch of `batch` samples) for the benchmark's iterations and sets the counters.
template <class Step>
void measure(benchmark::State& state, int batch, double macs_per_sample, Step&& step) {
  step();  // warm-up: buffers are allocated on the first pass
  const double cpu0 = process_cpu_seconds();
  const double wall0 = wall_seconds();
  for (auto _ : state) step();
  const double cpu = process_cpu_seconds() - cpu0;
  const double wall = wall_seconds() - wall0;
  const double samples = static_cast<double>(state.iterations()) * batch;
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
  state.counters["samples_per_cpu_s"] = samples / cpu;
  state.counters["cpu_util"] = cpu / wall;
  state.counters["gflops"] = 2.0 * macs_per_sample * samples / wall * 1e-9;
}

std::vector<std::uint8_t> random_bytes(std::size_t n, std::uint64_t seed) {
  nn::Rng rng(seed);
  std::vector<std::uint8_t> out(n);
  for (auto& b : out) b = static_cast<std::uint8_t>(rng.next() % 256);
  return out;
}

// Args: side, batch, threads.
void BM_ActorCriticForward(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const int batch = static_cast<int>(state.range(1));
  models::ActorCritic net({.height = side, .width = side}, static_cast<int>(state.range(2)));
  net.initialize(1);
  const auto obs = random_bytes(static_cast<std::size_t>(batch * side * side), 2);
  measure(state, batch, net.graph().forward_macs(), [&] { benchmark::DoNotOptimize(net.forward(obs, batch).data()); });
}

// One PPO minibatch step as learner/ppo_learner.cpp runs it: forward from bytes, PPO loss, backward,
// global-norm clipping to 0.5, Adam. Args: side, batch, threads.
void BM_ActorCriticTrainStep(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const int batch = static_cast<int>(state.range(1));
  models::ActorCritic net({.height = side, .width = side}, static_cast<int>(state.range(2)));
  net.initialize(1);
  nn::Adam adam(net.parameters());
  const auto obs = random_bytes(static_cast<std::size_t>(batch * side * side), 2);
  nn::Rng rng(3);
  const auto n = static_cast<std::size_t>(batch);
  std::vector<int> actions(n);
  std::vector<float> log_probs(n, -2.08f), advantages(n), returns(n), values(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    actions[i] = static_cast<int>(rng.next() % 8);
    advantages[i] = static_cast<float>(rng.uniform() - 0.5);
    returns[i] = static_cast<float>(rng.uniform());
  }
  const nn::PpoMinibatch minibatch{actions, log_probs, advantages, returns, values};
  nn::Tensor grad;
  nn::ThreadPool* pool = &net.graph().pool();
  measure(state, batch, 3.0 * net.graph().forward_macs(), [&] {
    const nn::Tensor& head = net.forward(obs, batch);
    nn::ppo_loss(head, minibatch, {}, grad);
    net.parameters().zero_grads();
    net.backward(grad);
    nn::clip_grad_norm(net.parameters().grads(), 0.5, pool);
    adam.step(net.parameters(), pool);
  });
}

// The default map predictor (11 + 11 layers) on encoded maps. Args: side, batch, threads.
void BM_MapPredictorForward(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const int batch = static_cast<int>(state.range(1));
  models::MapPredictor net({.height = side, .width = side}, static_cast<int>(state.range(2)));
  net.initialize(1);
  const auto cells = random_bytes(static_cast<std::size_t>(batch * side * side), 4);
  std::vector<std::uint8_t> codes(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    codes[i] = cells[i] % 3 == 0 ? models::kCellFree : cells[i] % 3 == 1 ? models::kCellObstacle : models::kCellUnknown;
  }
  nn::Tensor input;
  net.encode(codes, batch, side, side, input);
  measure(state, batch, net.graph().forward_macs(), [&] { benchmark::DoNotOptimize(net.forward(input).data()); });
}

// One supervised step: forward, BCE with logits over the valid cells, backward, Adam. Args: side, batch,
// threads.
void BM_MapPredictorTrainStep(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const int batch = static_cast<int>(state.range(1));
  models::MapPredictor net({.height = side, .width = side}, static_cast<int>(state.range(2)));
  net.initialize(1);
  nn::Adam adam(net.parameters(), {.lr = 1e-3f});
  const auto cells = random_bytes(static_cast<std::size_t>(batch * side * side), 4);
  std::vector<std::uint8_t> codes(cells.size());
  nn::Tensor targets(batch, {side, side, 1});
  for (std::size_t i = 0; i < cells.size(); ++i) {
    codes[i] = cells[i] % 3 == 0 ? models::kCellFree : cells[i] % 3 == 1 ? models::kCellObstacle : models::kCellUnknown;
    targets.data()[i] = cells[i] % 3 == 1 ? 1.0f : 0.0f;
  }
  nn::Tensor input, grad;
  net.encode(codes, batch, side, side, input);
  std::vector<std::uint8_t> mask;
  net.valid_mask(batch, side, side, mask);
  nn::ThreadPool* pool = &net.graph().pool();
  nn::BceOptions bce;
  bce.mask = mask;
  measure(state, batch, 3.0 * net.graph().forward_macs(), [&] {
    const nn::Tensor& logits = net.forward(input);
    nn::bce_with_logits(logits, targets, grad, bce);
    net.parameters().zero_grads();
    net.backward(grad);
    adam.step(net.parameters(), pool);
  });
}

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
