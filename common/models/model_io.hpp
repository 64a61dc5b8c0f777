#pragma once
// Checkpoints of the two models: the network and optionally its Adam state (common/nn/io/checkpoint.hpp),
// with metadata that makes the file self-describing:
//   "model.kind"          "actor_critic" or "map_predictor"
//   "model.config"        the model's config as JSON (enough to rebuild the network)
//   "model.architecture"  the layer graph as JSON (for people and other tools)
//   plus every key the caller passes in `extra` (training counters, PPO / observation settings, ...).
#include <filesystem>
#include <memory>

#include "common/models/actor_critic.hpp"
#include "common/models/map_predictor.hpp"
#include "common/nn/io/checkpoint.hpp"

namespace surveyor::models {

void save_model(const std::filesystem::path& path, const ActorCritic& model, const nn::Adam* adam,
                const nn::Metadata& extra = {});
void save_model(const std::filesystem::path& path, const MapPredictor& model, const nn::Adam* adam,
                const nn::Metadata& extra = {});

template <class Model>
struct LoadedModel {
  std::unique_ptr<Model> model;
  std::unique_ptr<nn::Adam> optimizer;  // with the saved state, or null if the file has none
  nn::Metadata metadata;
};

// Rebuilds the model the file describes on `threads` threads and loads its weights (and Adam state).
// Throws std::runtime_error naming the file and what is wrong (another model kind, a bad config, a tensor
// that is missing or has the wrong shape or dtype, a damaged file).
[[nodiscard]] LoadedModel<ActorCritic> load_actor_critic(const std::filesystem::path& path, int threads = 1);
[[nodiscard]] LoadedModel<MapPredictor> load_map_predictor(const std::filesystem::path& path, int threads = 1);

}  // namespace surveyor::models
