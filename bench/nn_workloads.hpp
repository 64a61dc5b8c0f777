#pragma once
// The NN throughput workloads shared by `surveyor bench nn` (tools/cmd_bench.cpp) and the Google Benchmark
// binary surveyor_bench_nn (bench/nn_bench.cpp): one of the paper's two networks, a forward pass or one
// training step, at an explicit batch and thread count, and the timer both report from.
//
// A training step is what the trainers run: for the actor-critic one PPO minibatch as
// learner/ppo_learner.cpp runs it (forward from observation bytes, PPO loss, backward, global-norm clipping
// to 0.5, Adam); for the map predictor forward, BCE with logits over the valid cells, backward, Adam.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace surveyor::bench {

enum class Net { kActorCritic, kMapPredictor };
enum class Op { kForward, kTrainStep };

[[nodiscard]] std::string_view net_name(Net net);  // "actor_critic", "map_predictor"
[[nodiscard]] std::string_view op_name(Op op);     // "forward", "train_step"

struct WorkloadSpec {
  Net net = Net::kActorCritic;
  Op op = Op::kForward;
  int side = 64;  // observation side (actor-critic, >= 36) or map side (map predictor, padded to its stride)
  int batch = 1;
  int threads = 1;
};

// Issue 3's rows at one side and thread count: actor-critic forward at batch 1 and 64 and train step at
// batch 256; map predictor forward at batch 1 and train step at batch 32.
[[nodiscard]] std::vector<WorkloadSpec> standard_workloads(int side, int threads);

class Workload {
 public:
  explicit Workload(const WorkloadSpec& spec) : spec_(spec) {}
  Workload(const Workload&) = delete;
  Workload& operator=(const Workload&) = delete;
  virtual ~Workload() = default;

  // One batch: a forward pass, or one training step.
  virtual void step() = 0;
  // Multiply-adds of one step; a training step counts three forward passes (forward, input gradients,
  // weight gradients).
  [[nodiscard]] virtual double macs_per_step() const = 0;
  // The network's input per sample as HxWxC, e.g. "64x64x1" (the map predictor's is padded and one-hot).
  [[nodiscard]] virtual std::string input() const = 0;
  [[nodiscard]] const WorkloadSpec& spec() const { return spec_; }

 private:
  WorkloadSpec spec_;
};

// Builds and initialises the network and its inputs. Throws std::invalid_argument naming what is out of
// range (side, batch, threads).
[[nodiscard]] std::unique_ptr<Workload> make_workload(const WorkloadSpec& spec);

// What a run of steps measured.
struct Measurement {
  std::int64_t steps = 0;
  double samples = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // the process's CPU time over all its threads
  double macs = 0.0;   // multiply-adds of all the steps

  [[nodiscard]] double samples_per_s() const { return samples / wall_s; }
  [[nodiscard]] double samples_per_cpu_s() const { return samples / cpu_s; }
  [[nodiscard]] double cpu_util() const { return cpu_s / wall_s; }  // 2.0: both cores were ours
  [[nodiscard]] double gflops() const { return 2.0 * macs / wall_s * 1e-9; }
};

// Wall and process CPU time since construction.
class Stopwatch {
 public:
  Stopwatch();
  // The measurement of `steps` steps of `workload` since construction.
  [[nodiscard]] Measurement stop(const Workload& workload, std::int64_t steps) const;

 private:
  double wall0_, cpu0_;
};

struct MeasureOptions {
  double min_seconds = 1.0;     // time steps until this much wall time passed (at least one step) ...
  std::int64_t iterations = 0;  // ... or, when > 0, exactly this many steps
};

// One untimed warm-up step (buffers are allocated on the first pass), then the timed steps.
[[nodiscard]] Measurement measure(Workload& workload, const MeasureOptions& options);

}  // namespace surveyor::bench
