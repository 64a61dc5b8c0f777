#include "common/models/model_io.hpp"

#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace surveyor::models {
namespace {

template <class Model>
void save(const std::filesystem::path& path, const Model& model, const char* kind, const nn::Adam* adam,
          const nn::Metadata& extra) {
  nn::Metadata metadata = extra;
  metadata["model.kind"] = kind;
  metadata["model.config"] = model.config().to_json().dump();
  metadata["model.architecture"] = model.architecture().at("graph").dump();
  nn::save_checkpoint(path, model.parameters(), adam, metadata);
}

template <class Model, class Config>
LoadedModel<Model> load(const std::filesystem::path& path, const char* kind, int threads) {
  const auto file = nn::SafetensorsReader::from_file(path);
  const auto& metadata = file.metadata();
  const auto k = metadata.find("model.kind");
  if (k == metadata.end() || k->second != kind) {
    throw std::runtime_error(fmt::format("checkpoint {}: model.kind is '{}', expected '{}'", path.string(),
                                         k == metadata.end() ? "" : k->second, kind));
  }
  const auto c = metadata.find("model.config");
  if (c == metadata.end()) throw std::runtime_error(fmt::format("checkpoint {}: no model.config", path.string()));
  Config config;
  try {
    config = Config::from_json(nlohmann::json::parse(c->second));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("checkpoint {}: bad model.config: {}", path.string(), e.what()));
  }
  LoadedModel<Model> loaded;
  loaded.model = std::make_unique<Model>(config, threads);
  auto adam = std::make_unique<nn::Adam>(loaded.model->parameters(), nn::adam_config_from(metadata));
  const auto result = nn::load_checkpoint(file, loaded.model->parameters(), adam.get());
  if (result.has_optimizer) loaded.optimizer = std::move(adam);
  loaded.metadata = result.metadata;
  return loaded;
}

}  // namespace

void save_model(const std::filesystem::path& path, const ActorCritic& model, const nn::Adam* adam,
                const nn::Metadata& extra) {
  save(path, model, "actor_critic", adam, extra);
}

void save_model(const std::filesystem::path& path, const MapPredictor& model, const nn::Adam* adam,
                const nn::Metadata& extra) {
  save(path, model, "map_predictor", adam, extra);
}

LoadedModel<ActorCritic> load_actor_critic(const std::filesystem::path& path, int threads) {
  return load<ActorCritic, ActorCriticConfig>(path, "actor_critic", threads);
}

LoadedModel<MapPredictor> load_map_predictor(const std::filesystem::path& path, int threads) {
  return load<MapPredictor, MapPredictorConfig>(path, "map_predictor", threads);
}

}  // namespace surveyor::models
