#include "learner/checkpoint.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/models/model_io.hpp"

namespace surveyor::learner {
namespace {

nlohmann::json rng_json(const nn::Rng::State& s) { return nlohmann::json::array({s[0], s[1], s[2], s[3]}); }

nn::Rng::State rng_from_json(const nlohmann::json& j) {
  nn::Rng::State s{};
  if (!j.is_array() || j.size() != s.size()) throw std::invalid_argument("an RNG state must be 4 unsigned integers");
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = j.at(i).get<std::uint64_t>();
  return s;
}

nlohmann::json envs_json(const rl::VecEnvSnapshot& s) {
  nlohmann::json envs = nlohmann::json::array();
  for (const auto& e : s.envs) {
    std::string actions(e.actions.size(), '0');
    for (std::size_t t = 0; t < e.actions.size(); ++t) actions[t] = static_cast<char>('0' + e.actions[t]);
    envs.push_back({{"map", e.map_index}, {"start", e.start_cell}, {"actions", actions}, {"endgame", e.endgame}});
  }
  return {{"rng", s.rng_state}, {"episodes", envs}};
}

rl::VecEnvSnapshot envs_from_json(const nlohmann::json& j) {
  rl::VecEnvSnapshot s;
  s.rng_state = j.at("rng").get<std::uint64_t>();
  for (const auto& e : j.at("episodes")) {
    rl::EnvSnapshot env{e.at("map").get<int>(), e.at("start").get<int>(), {}, e.value("endgame", false)};
    for (const char a : e.at("actions").get<std::string>()) {
      if (a < '0' || a > '7') throw std::invalid_argument(fmt::format("envs: action '{}' is not 0..7", a));
      env.actions.push_back(static_cast<std::uint8_t>(a - '0'));
    }
    s.envs.push_back(std::move(env));
  }
  return s;
}

const std::string& field(const nn::Metadata& m, const std::string& key, const std::filesystem::path& path) {
  const auto it = m.find(key);
  if (it == m.end()) throw std::runtime_error(fmt::format("{}: metadata field '{}' is missing", path.string(), key));
  return it->second;
}

models::ActorCriticConfig network_config(const PpoConfig& config) {
  models::ActorCriticConfig c;
  c.height = c.width = config.obs_output;
  c.channels = vec_env_config(config, 1, 0).observation.channels();
  c.input_scale = config.obs_scale;
  return c;
}

}  // namespace

std::unique_ptr<rl::Policy> make_policy(const PpoConfig& config, int threads) {
  auto model = std::make_unique<models::ActorCritic>(network_config(config), threads);
  model->initialize(config.seed);
  return learner::make_policy(std::move(model), config);
}

void save_policy_checkpoint(const std::filesystem::path& path, const rl::Policy& policy, const nn::Adam* adam,
                            const PolicyCheckpoint& info) {
  PpoConfig config = info.config;
  const TrainingCounters& c = info.counters;
  const nlohmann::json counters{{"updates", c.updates},
                                {"env_steps", c.env_steps},
                                {"demonstration_steps", c.demonstration_steps},
                                {"policy_version", c.policy_version},
                                {"sampling_rng", rng_json(c.sampling_rng)},
                                {"shuffle_rng", rng_json(c.shuffle_rng)},
                                {"chunk_sequence", c.chunk_sequence},
                                {"envs", envs_json(c.envs)}};
  const nn::Metadata extra{{"ppo.config", ppo_config_table(config).to_json().dump()},
                           {"ppo.counters", counters.dump()},
                           {"ppo.maps", info.maps_label},
                           {"ppo.extra", info.extra.is_null() ? "{}" : info.extra.dump()}};
  models::save_model(path, policy.model(), adam, extra);
}

LoadedPolicy load_policy_checkpoint(const std::filesystem::path& path, int threads) {
  models::LoadedModel<models::ActorCritic> loaded = models::load_actor_critic(path, threads);
  LoadedPolicy out;
  const nn::Metadata& m = loaded.metadata;
  try {
    ConfigTable table = ppo_config_table(out.info.config);
    const nlohmann::json config = nlohmann::json::parse(field(m, "ppo.config", path));
    // Checkpoints written before the field existed were trained around a planner without the tour weight.
    if (config.is_object() && !config.contains("planner_tour_weight")) out.info.config.planner_tour_weight = 0.0;
    table.load_json(config, path.string() + ": ppo.config");
    validate(out.info.config);
    const nlohmann::json c = nlohmann::json::parse(field(m, "ppo.counters", path));
    out.info.counters.updates = c.at("updates").get<std::int64_t>();
    out.info.counters.env_steps = c.at("env_steps").get<std::int64_t>();
    out.info.counters.demonstration_steps = c.at("demonstration_steps").get<std::int64_t>();
    out.info.counters.policy_version = c.at("policy_version").get<std::uint64_t>();
    out.info.counters.sampling_rng = rng_from_json(c.at("sampling_rng"));
    out.info.counters.shuffle_rng = rng_from_json(c.at("shuffle_rng"));
    out.info.counters.chunk_sequence = c.at("chunk_sequence").get<std::uint64_t>();
    out.info.counters.envs = envs_from_json(c.at("envs"));
    out.info.maps_label = field(m, "ppo.maps", path);
    out.info.extra = nlohmann::json::parse(field(m, "ppo.extra", path));
  } catch (const std::runtime_error&) {
    throw;
  } catch (const std::exception& e) {  // JSON parse / type errors, out-of-range config values
    throw std::runtime_error(fmt::format("{}: malformed PPO metadata: {}", path.string(), e.what()));
  }
  const models::ActorCriticConfig expected = network_config(out.info.config);
  const models::ActorCriticConfig& actual = loaded.model->config();
  if (actual.height != expected.height || actual.width != expected.width || actual.channels != expected.channels ||
      actual.input_scale != expected.input_scale) {
    throw std::runtime_error(
        fmt::format("{}: the network ({}x{}x{}, input scale {}) does not match ppo.config ({}x{}x{}, {})",
                    path.string(), actual.height, actual.width, actual.channels, actual.input_scale, expected.height,
                    expected.width, expected.channels, expected.input_scale));
  }
  out.policy = make_policy(std::move(loaded.model), out.info.config);
  out.optimizer = std::move(loaded.optimizer);
  return out;
}

void warm_start_policy(rl::Policy& target, const rl::Policy& source) {
  nn::ParameterStore& dst = target.parameters();
  const nn::ParameterStore& src = source.parameters();
  for (std::size_t t = 0; t < dst.layout().size(); ++t) {
    const nn::ParameterInfo& d = dst.layout()[t];
    const int s_index = src.find(d.name);
    if (s_index < 0) throw std::runtime_error(fmt::format("warm start: the source policy has no tensor '{}'", d.name));
    const nn::ParameterInfo& s = src.layout()[static_cast<std::size_t>(s_index)];
    const std::span<float> out = dst.value(static_cast<int>(t));
    const std::span<const float> in = src.value(s_index);
    if (s.shape == d.shape) {
      std::copy(in.begin(), in.end(), out.begin());
      continue;
    }
    const bool widened_input = d.shape.size() == 4 && s.shape.size() == 4 && s.shape[0] == d.shape[0] &&
                               s.shape[1] == d.shape[1] && s.shape[3] == d.shape[3] && s.shape[2] < d.shape[2];
    if (!widened_input) {
      throw std::runtime_error(fmt::format("warm start: tensor '{}' has shape [{}] in the source, [{}] here", d.name,
                                           fmt::join(s.shape, ", "), fmt::join(d.shape, ", ")));
    }
    const auto taps = static_cast<std::size_t>(d.shape[0]) * static_cast<std::size_t>(d.shape[1]);
    const auto in_src = static_cast<std::size_t>(s.shape[2]);
    const auto in_dst = static_cast<std::size_t>(d.shape[2]);
    const auto outs = static_cast<std::size_t>(d.shape[3]);
    std::fill(out.begin(), out.end(), 0.0F);
    for (std::size_t k = 0; k < taps; ++k) {
      for (std::size_t c = 0; c < in_src; ++c) {
        std::copy_n(in.begin() + static_cast<std::ptrdiff_t>((k * in_src + c) * outs), outs,
                    out.begin() + static_cast<std::ptrdiff_t>((k * in_dst + c) * outs));
      }
    }
  }
}

}  // namespace surveyor::learner
