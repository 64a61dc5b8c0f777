#include "bench/nn_workloads.hpp"

#include <ctime>
#include <stdexcept>

#include <fmt/format.h>

#include "common/models/actor_critic.hpp"
#include "common/models/map_predictor.hpp"
#include "common/nn/losses/bce.hpp"
#include "common/nn/losses/ppo_loss.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/optim/grad_clip.hpp"
#include "common/nn/rng.hpp"

namespace surveyor::bench {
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

std::vector<std::uint8_t> random_bytes(std::size_t n, std::uint64_t seed) {
  nn::Rng rng(seed);
  std::vector<std::uint8_t> out(n);
  for (auto& b : out) b = static_cast<std::uint8_t>(rng.next() % 256);
  return out;
}

std::size_t count(int batch, int side) {
  return static_cast<std::size_t>(batch) * static_cast<std::size_t>(side) * static_cast<std::size_t>(side);
}

class ActorCriticWorkload final : public Workload {
 public:
  explicit ActorCriticWorkload(const WorkloadSpec& spec)
      : Workload(spec),
        net_({.height = spec.side, .width = spec.side}, spec.threads),
        adam_(net_.parameters()),
        obs_(random_bytes(count(spec.batch, spec.side), 2)) {
    net_.initialize(1);
    if (spec.op == Op::kTrainStep) {
      nn::Rng rng(3);
      const auto n = static_cast<std::size_t>(spec.batch);
      actions_.resize(n);
      log_probs_.assign(n, -2.08f);  // log(1/8): a fresh policy
      advantages_.resize(n);
      returns_.resize(n);
      values_.assign(n, 0.0f);
      for (std::size_t i = 0; i < n; ++i) {
        actions_[i] = static_cast<int>(rng.next() % 8);
        advantages_[i] = static_cast<float>(rng.uniform() - 0.5);
        returns_[i] = static_cast<float>(rng.uniform());
      }
    }
  }

  void step() override {
    const nn::Tensor& head = net_.forward(obs_, spec().batch);
    if (spec().op == Op::kForward) {
      sink_ = head.data()[0];
      return;
    }
    const nn::PpoMinibatch minibatch{actions_, log_probs_, advantages_, returns_, values_};
    nn::ppo_loss(head, minibatch, {}, grad_);
    net_.parameters().zero_grads();
    net_.backward(grad_);
    nn::ThreadPool* pool = &net_.graph().pool();
    nn::clip_grad_norm(net_.parameters().grads(), 0.5, pool);
    adam_.step(net_.parameters(), pool);
  }

  [[nodiscard]] double macs_per_step() const override {
    const double passes = spec().op == Op::kTrainStep ? 3.0 : 1.0;
    return passes * net_macs_ * spec().batch;
  }
  [[nodiscard]] std::string input() const override { return input_; }

 private:
  models::ActorCritic net_;
  nn::Adam adam_;
  std::vector<std::uint8_t> obs_;
  std::vector<int> actions_;
  std::vector<float> log_probs_, advantages_, returns_, values_;
  nn::Tensor grad_;
  double net_macs_ = net_.graph().forward_macs();
  std::string input_ = net_.graph().input_shape().str();
  volatile float sink_ = 0.0f;  // keeps the forward result observable
};

models::MapPredictorConfig predictor_config(int side) {
  models::MapPredictorConfig config;
  const int stride = config.total_stride();
  config.height = config.width = (side + stride - 1) / stride * stride;
  return config;
}

class MapPredictorWorkload final : public Workload {
 public:
  explicit MapPredictorWorkload(const WorkloadSpec& spec)
      : Workload(spec), net_(predictor_config(spec.side), spec.threads), adam_(net_.parameters(), {.lr = 1e-3f}) {
    net_.initialize(1);
    const auto cells = random_bytes(count(spec.batch, spec.side), 4);
    std::vector<std::uint8_t> codes(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const int k = cells[i] % 3;
      codes[i] = k == 0 ? models::kCellFree : k == 1 ? models::kCellObstacle : models::kCellUnknown;
    }
    net_.encode(codes, spec.batch, spec.side, spec.side, input_);
    if (spec.op == Op::kTrainStep) {
      // Targets on the padded grid (the padding is masked out of the loss).
      const int h = net_.padded(spec.side);
      targets_ = nn::Tensor(spec.batch, {h, h, 1});
      for (int n = 0; n < spec.batch; ++n) {
        for (int y = 0; y < spec.side; ++y) {
          for (int x = 0; x < spec.side; ++x) {
            const std::size_t src =
                (static_cast<std::size_t>(n) * static_cast<std::size_t>(spec.side) + static_cast<std::size_t>(y)) *
                    static_cast<std::size_t>(spec.side) +
                static_cast<std::size_t>(x);
            const std::size_t dst =
                (static_cast<std::size_t>(n) * static_cast<std::size_t>(h) + static_cast<std::size_t>(y)) *
                    static_cast<std::size_t>(h) +
                static_cast<std::size_t>(x);
            targets_.data()[dst] = codes[src] == models::kCellObstacle ? 1.0f : 0.0f;
          }
        }
      }
      net_.valid_mask(spec.batch, spec.side, spec.side, mask_);
      bce_.mask = mask_;
    }
  }

  void step() override {
    const nn::Tensor& logits = net_.forward(input_);
    if (spec().op == Op::kForward) {
      sink_ = logits.data()[0];
      return;
    }
    nn::bce_with_logits(logits, targets_, grad_, bce_);
    net_.parameters().zero_grads();
    net_.backward(grad_);
    adam_.step(net_.parameters(), &net_.graph().pool());
  }

  [[nodiscard]] double macs_per_step() const override {
    const double passes = spec().op == Op::kTrainStep ? 3.0 : 1.0;
    return passes * net_macs_ * spec().batch;
  }
  [[nodiscard]] std::string input() const override { return input_shape_; }

 private:
  models::MapPredictor net_;
  nn::Adam adam_;
  nn::Tensor input_, targets_, grad_;
  std::vector<std::uint8_t> mask_;
  nn::BceOptions bce_;
  double net_macs_ = net_.graph().forward_macs();
  std::string input_shape_ = net_.graph().input_shape().str();
  volatile float sink_ = 0.0f;
};

}  // namespace

std::string_view net_name(Net net) { return net == Net::kActorCritic ? "actor_critic" : "map_predictor"; }
std::string_view op_name(Op op) { return op == Op::kForward ? "forward" : "train_step"; }

std::vector<WorkloadSpec> standard_workloads(int side, int threads) {
  return {
      {Net::kActorCritic, Op::kForward, side, 1, threads},     {Net::kActorCritic, Op::kForward, side, 64, threads},
      {Net::kActorCritic, Op::kTrainStep, side, 256, threads}, {Net::kMapPredictor, Op::kForward, side, 1, threads},
      {Net::kMapPredictor, Op::kTrainStep, side, 32, threads},
  };
}

std::unique_ptr<Workload> make_workload(const WorkloadSpec& spec) {
  if (spec.batch < 1) throw std::invalid_argument(fmt::format("bench: batch {} (need at least 1)", spec.batch));
  if (spec.threads < 1 || spec.threads > 256) {
    throw std::invalid_argument(fmt::format("bench: threads {} outside [1, 256]", spec.threads));
  }
  if (spec.net == Net::kActorCritic) {
    if (spec.side < 36 || spec.side > 1024) {
      throw std::invalid_argument(
          fmt::format("bench: side {} outside [36, 1024] (the actor-critic's observation)", spec.side));
    }
    return std::make_unique<ActorCriticWorkload>(spec);
  }
  if (spec.side < 1 || spec.side > 1024) {
    throw std::invalid_argument(fmt::format("bench: side {} outside [1, 1024] (the map predictor's map)", spec.side));
  }
  return std::make_unique<MapPredictorWorkload>(spec);
}

Stopwatch::Stopwatch() : wall0_(wall_seconds()), cpu0_(process_cpu_seconds()) {}

Measurement Stopwatch::stop(const Workload& workload, std::int64_t steps) const {
  Measurement m;
  m.wall_s = wall_seconds() - wall0_;
  m.cpu_s = process_cpu_seconds() - cpu0_;
  m.steps = steps;
  m.samples = static_cast<double>(steps) * workload.spec().batch;
  m.macs = static_cast<double>(steps) * workload.macs_per_step();
  return m;
}

Measurement measure(Workload& workload, const MeasureOptions& options) {
  workload.step();
  const Stopwatch watch;
  const double start = wall_seconds();
  std::int64_t steps = 0;
  if (options.iterations > 0) {
    for (; steps < options.iterations; ++steps) workload.step();
  } else {
    do {
      workload.step();
      ++steps;
    } while (wall_seconds() - start < options.min_seconds);
  }
  return watch.stop(workload, steps);
}

}  // namespace surveyor::bench
