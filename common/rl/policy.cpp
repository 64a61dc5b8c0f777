#include "common/rl/policy.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::rl {

Policy::Policy(std::unique_ptr<nn::Graph> graph, const sim::ObservationConfig& observation, float input_scale)
    : graph_(std::move(graph)), observation_(observation), input_scale_(input_scale) {
  sim::validate_observation_config(observation_);
  const nn::Shape in = graph_->input_shape();
  if (in != nn::Shape{observation_.output, observation_.output, 1} || graph_->output_shape().size() != kNetOutputs) {
    throw std::invalid_argument(fmt::format("Policy: network maps {} to {}, expected {}x{}x1 to 9 outputs", in.str(),
                                            graph_->output_shape().str(), observation_.output, observation_.output));
  }
}

std::span<const float> Policy::forward(std::span<const std::uint8_t> observations, int batch) {
  const auto pixels = static_cast<std::size_t>(observation_.pixels());
  if (observations.size() != pixels * static_cast<std::size_t>(batch)) {
    throw std::invalid_argument(fmt::format("Policy::forward: {} bytes for a batch of {} images of {} pixels",
                                            observations.size(), batch, pixels));
  }
  const nn::Tensor& out = graph_->forward_bytes(observations, batch, graph_->input_shape(), input_scale_);
  return out.values();
}

void Policy::act(std::span<const std::uint8_t> observations, int batch, nn::Rng& rng, std::span<int> actions,
                 std::span<float> log_probs, std::span<float> values) {
  const std::span<const float> out = forward(observations, batch);
  for (int i = 0; i < batch; ++i) {
    const float* o = out.data() + static_cast<std::size_t>(i) * kNetOutputs;
    const auto k = static_cast<std::size_t>(i);
    actions[k] = sample_action(o, rng, &log_probs[k]);
    values[k] = o[kNumActions];
  }
}

void Policy::values(std::span<const std::uint8_t> observations, int batch, std::span<float> values) {
  const std::span<const float> out = forward(observations, batch);
  for (int i = 0; i < batch; ++i) values[static_cast<std::size_t>(i)] = out[static_cast<std::size_t>(i) * kNetOutputs + kNumActions];
}

}  // namespace surveyor::rl
