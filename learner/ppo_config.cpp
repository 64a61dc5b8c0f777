#include "learner/ppo_config.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "common/planning/frontier_planner.hpp"
#include "common/predict/predictor.hpp"
#include "common/predict/synthesized_view.hpp"
#include "common/sim/mapping_env.hpp"

namespace surveyor::learner {

std::vector<std::uint8_t> frontier_moves(const Map& map, const sim::EnvConfig& env_config,
                                         const planning::FrontierConfig& planner_config) {
  sim::MappingEnv env(env_config);
  env.reset(map, map.start);
  planning::FrontierPlanner planner(planner_config);
  std::vector<std::uint8_t> moves;
  while (!env.done()) {
    const std::optional<int> a = planner.act({env.knowledge(), env.agent(), env.rays()});
    if (!a) break;  // nothing reachable left to expose
    moves.push_back(static_cast<std::uint8_t>(*a));
    (void)env.step(*a);
  }
  return moves;
}

predict::Thresholds prediction_thresholds(predict::Thresholds checkpoint, double delta_free, double delta_obstacle) {
  if (delta_free >= 0.0) checkpoint.delta_free = delta_free;
  if (delta_obstacle >= 0.0) checkpoint.delta_obstacle = delta_obstacle;
  return checkpoint;
}

planning::FrontierConfig hint_planner_config(const PpoConfig& config) {
  planning::FrontierConfig planner;
  planner.tour_weight = config.planner_tour_weight;
  planner.lambda = config.planner_lambda;
  return planner;
}

std::unique_ptr<rl::Policy> make_policy(std::unique_ptr<models::ActorCritic> network, const PpoConfig& config) {
  const rl::VecEnvConfig v = vec_env_config(config, 1, 0);
  return std::make_unique<rl::Policy>(std::move(network), v.observation, config.frontier_prior, v.goal_actions);
}

std::vector<double> goal_lambdas(const PpoConfig& config) {
  if (config.goal_lambdas.empty()) return {};
  return parse_number_list(config.goal_lambdas, "config field 'goal_lambdas'");
}

ConfigTable ppo_config_table(PpoConfig& c) {
  ConfigTable t;
  t.add("target_exposure", &c.target_exposure, "episode succeeds at this exposure, (0, 1]");
  t.add("max_steps", &c.max_steps, "episode step limit");
  t.add("collision_penalty", &c.collision_penalty, "l: extra penalty of a collision");
  t.add("exposure_reward_scale", &c.exposure_reward_scale, "d: reward per newly exposed cell at E = 1");
  t.add("exposure_reward_linear", &c.exposure_reward_linear, "w: reward d * n_new * (E^4 + w); 0 = the paper's");
  t.add("exposure_reward_integral", &c.exposure_reward_integral,
        "reward the exposure gained up to the target as d * N * the integral of (E^4 + w): a potential, so with gamma "
        "1 the return is a constant minus the steps (false = the paper's d * n_new * (E^4 + w))");
  t.add("obs_window", &c.obs_window, "agent-centred crop side in cells");
  t.add("obs_output", &c.obs_output, "network input side in pixels");
  t.add("obs_pooling", &c.obs_pooling, "pooling of the crop: max | mean");
  t.add("obs_global_window", &c.obs_global_window, "crop side of a second, global channel (0 = off)");
  t.add("obs_global_pooling", &c.obs_global_pooling, "pooling of the global channel: max | mean");
  t.add("obs_scale", &c.obs_scale, "network input = cell value * obs_scale");
  t.add("random_start", &c.random_start, "training episodes start on a random free cell");
  t.add("endgame_fraction", &c.endgame_fraction,
        "fraction of training episodes started where the frontier planner reached an end-game exposure (0 = off)");
  t.add("endgame_min_exposure", &c.endgame_min_exposure, "lowest exposure of an end-game start");
  t.add("endgame_max_exposure", &c.endgame_max_exposure, "highest exposure of an end-game start (< target_exposure)");
  t.add("frontier_prior", &c.frontier_prior,
        "action prior: added to the logit of the frontier planner's move (0 = off, the paper's policy)");
  t.add("prior_kl_coef", &c.prior_kl_coef, "loss weight of KL(policy || frontier prior) (needs frontier_prior > 0)");
  t.add("goal_max_moves", &c.goal_max_moves,
        "> 0: actions are the frontier planner's 8 best goals, at most this many moves each (0 = moves)");
  t.add("goal_lambdas", &c.goal_lambdas,
        "goal actions: 7 comma-separated lambdas make the actions planners that drive goal_max_moves moves (0: the "
        "ranking planner, k: lambda k, no end game) instead of ranks (\"\" = ranks)");
  t.add("predictor", &c.predictor,
        "ppo+pred: map-predictor checkpoint whose synthesised map the policy plans on (goal actions; \"\" = off)");
  t.add("predictor_delta_free", &c.predictor_delta_free, "ppo+pred: delta_free (-1 = the predictor checkpoint's)");
  t.add("predictor_delta_obstacle", &c.predictor_delta_obstacle,
        "ppo+pred: delta_obstacle (-1 = the predictor checkpoint's)");
  t.add("predict_every_cells", &c.predict_every_cells, "ppo+pred: re-run the predictor after this many new cells");
  t.add("predictor_use", &c.predictor_use,
        "ppo+pred: map (plan on the synthesised map) | prior (observed map, predicted obstacles stop the goal "
        "ranking's rays, as frontier+prior)");
  t.add("planner_tour_weight", &c.planner_tour_weight,
        "tour weight of the frontier planner that ranks goal actions, hints the prior and teaches (>= 0)");
  t.add("planner_lambda", &c.planner_lambda, "cost weight (lambda) of that frontier planner (>= 0)");
  t.add("env_threads", &c.env_threads, "threads stepping the training envs and their hint planners");
  t.add("num_envs", &c.num_envs, "environments stepped together");
  t.add("num_steps", &c.num_steps, "rollout length per env per update");
  t.add("total_env_steps", &c.total_env_steps, "training budget in env steps");
  t.add("seed", &c.seed, "seed of weights, sampling and env choice");
  t.add("learning_rate", &c.learning_rate, "Adam step size");
  t.add("anneal_lr", &c.anneal_lr, "anneal the learning rate linearly to 0");
  t.add("gamma", &c.gamma, "discount factor per move (a goal decision of k moves: gamma^k)");
  t.add("gae_lambda", &c.gae_lambda, "GAE lambda");
  t.add("num_minibatches", &c.num_minibatches, "minibatches per epoch");
  t.add("update_epochs", &c.update_epochs, "epochs per rollout");
  t.add("norm_adv", &c.norm_adv, "normalise advantages per minibatch");
  t.add("clip_coef", &c.clip_coef, "surrogate clipping coefficient");
  t.add("clip_vloss", &c.clip_vloss, "clip the value loss");
  t.add("ent_coef", &c.ent_coef, "entropy bonus coefficient");
  t.add("vf_coef", &c.vf_coef, "value loss coefficient");
  t.add("max_grad_norm", &c.max_grad_norm, "global gradient-norm clip");
  t.add("reward_scale", &c.reward_scale, "PPO trains on reward * reward_scale");
  t.add("bc_steps", &c.bc_steps, "imitation warm start: env steps of frontier demonstrations (0 = off)");
  t.add("bc_epochs", &c.bc_epochs, "imitation warm start: behaviour-cloning passes over the demonstrations");
  t.add("bc_learning_rate", &c.bc_learning_rate, "imitation warm start: Adam step size");
  t.add("bc_dagger_rounds", &c.bc_dagger_rounds, "imitation warm start: DAgger rounds (policy drives, planner labels)");
  t.add("bc_labels", &c.bc_labels, "imitation warm start from a goal-labels file (goal actions; \"\" = off)");
  t.add("bc_label_temperature", &c.bc_label_temperature, "goal labels: soft-target temperature, steps");
  t.add("bc_label_margin", &c.bc_label_margin, "goal labels: steps a deviation must save over the planner");
  t.add("bc_label_symmetries", &c.bc_label_symmetries, "goal labels: fit under random flips / quarter turns");
  t.add("threads", &c.threads, "NN threads of the learner");
  t.add("checkpoint_every", &c.checkpoint_every, "updates between checkpoints (0 = end only)");
  t.add("keep_checkpoints", &c.keep_checkpoints, "periodic checkpoints kept");
  t.add("log_every_seconds", &c.log_every_seconds, "seconds between progress lines");
  return t;
}

void validate(const PpoConfig& c) {
  auto bad = [](const char* field, const auto& value, const char* rule) {
    throw std::invalid_argument(fmt::format("config field '{}' = {} {}", field, value, rule));
  };
  if (!(c.target_exposure > 0.0 && c.target_exposure <= 1.0))
    bad("target_exposure", c.target_exposure, "is outside (0, 1]");
  if (!(c.obs_scale > 0.0F)) bad("obs_scale", c.obs_scale, "must be > 0");
  if (c.num_envs < 1) bad("num_envs", c.num_envs, "must be >= 1");
  if (c.num_steps < 1) bad("num_steps", c.num_steps, "must be >= 1");
  if (c.num_minibatches < 1 || c.batch_size() % c.num_minibatches != 0) {
    bad("num_minibatches", c.num_minibatches, "must divide num_envs * num_steps");
  }
  if (c.update_epochs < 1) bad("update_epochs", c.update_epochs, "must be >= 1");
  if (c.total_env_steps < c.batch_size()) bad("total_env_steps", c.total_env_steps, "is smaller than one rollout");
  if (!(c.learning_rate > 0.0)) bad("learning_rate", c.learning_rate, "must be > 0");
  if (!(c.gamma > 0.0F && c.gamma <= 1.0F)) bad("gamma", c.gamma, "is outside (0, 1]");
  if (!(c.gae_lambda >= 0.0F && c.gae_lambda <= 1.0F)) bad("gae_lambda", c.gae_lambda, "is outside [0, 1]");
  if (!(c.clip_coef > 0.0F)) bad("clip_coef", c.clip_coef, "must be > 0");
  if (!(c.max_grad_norm > 0.0F)) bad("max_grad_norm", c.max_grad_norm, "must be > 0");
  if (!(c.reward_scale > 0.0F)) bad("reward_scale", c.reward_scale, "must be > 0");
  if (c.bc_steps < 0) bad("bc_steps", c.bc_steps, "must be >= 0");
  if (!(c.endgame_fraction >= 0.0 && c.endgame_fraction <= 1.0))
    bad("endgame_fraction", c.endgame_fraction, "is outside [0, 1]");
  if (c.endgame_fraction > 0.0) {
    if (!(c.endgame_min_exposure > 0.0 && c.endgame_min_exposure <= c.endgame_max_exposure))
      bad("endgame_min_exposure", c.endgame_min_exposure, "must be > 0 and <= endgame_max_exposure");
    if (!(c.endgame_max_exposure < c.target_exposure))
      bad("endgame_max_exposure", c.endgame_max_exposure, "must be < target_exposure");
  }
  if (!(c.frontier_prior >= 0.0F && c.frontier_prior <= 50.0F))
    bad("frontier_prior", c.frontier_prior, "is outside [0, 50]");
  if (!(c.prior_kl_coef >= 0.0F && c.prior_kl_coef <= 100.0F))
    bad("prior_kl_coef", c.prior_kl_coef, "is outside [0, 100]");
  if (c.prior_kl_coef > 0.0F && c.frontier_prior == 0.0F)
    bad("prior_kl_coef", c.prior_kl_coef, "needs frontier_prior > 0 (there is no prior to stay near)");
  if (c.env_threads < 1 || c.env_threads > 64) bad("env_threads", c.env_threads, "is outside 1..64");
  if (c.goal_max_moves < 0 || c.goal_max_moves > c.max_steps)
    bad("goal_max_moves", c.goal_max_moves, "is outside 0..max_steps");
  if (!c.goal_lambdas.empty()) {
    if (c.goal_max_moves == 0) bad("goal_lambdas", c.goal_lambdas, "needs goal actions (goal_max_moves > 0)");
    const std::vector<double> lambdas = goal_lambdas(c);
    if (lambdas.size() != rl::kGoalActions - 1) bad("goal_lambdas", c.goal_lambdas, "must hold 7 lambdas");
    if (!std::ranges::all_of(lambdas, [](double l) { return l >= 0.0; }))
      bad("goal_lambdas", c.goal_lambdas, "must be >= 0");
  }
  if (!c.predictor.empty()) {
    if (c.goal_max_moves == 0) bad("predictor", c.predictor, "needs goal actions (goal_max_moves > 0)");
    if (c.endgame_fraction > 0.0) bad("predictor", c.predictor, "takes no end-game starts (endgame_fraction: 0)");
    if (c.bc_steps != 0 || c.bc_dagger_rounds != 0 || !c.bc_labels.empty())
      bad("predictor", c.predictor, "has no imitation warm start (bc_steps, bc_dagger_rounds: 0, bc_labels: \"\")");
  }
  for (const auto& [value, field] : {std::pair{c.predictor_delta_free, "predictor_delta_free"},
                                     std::pair{c.predictor_delta_obstacle, "predictor_delta_obstacle"}}) {
    if (value != -1.0 && !(value >= 0.0 && value <= 1.0)) bad(field, value, "is outside [0, 1] (or -1)");
  }
  if (c.predict_every_cells < 1) bad("predict_every_cells", c.predict_every_cells, "must be >= 1");
  if (c.predictor_use != "map" && c.predictor_use != "prior")
    bad("predictor_use", c.predictor_use, "must be map or prior");
  if (c.predictor_use == "prior" && c.predictor.empty()) bad("predictor_use", c.predictor_use, "needs a predictor");
  if (!(c.planner_tour_weight >= 0.0 && std::isfinite(c.planner_tour_weight)))
    bad("planner_tour_weight", c.planner_tour_weight, "must be finite and >= 0");
  if (!(c.planner_lambda >= 0.0 && std::isfinite(c.planner_lambda)))
    bad("planner_lambda", c.planner_lambda, "must be finite and >= 0");
  if (c.bc_epochs < 1) bad("bc_epochs", c.bc_epochs, "must be >= 1");
  if (!(c.bc_learning_rate > 0.0)) bad("bc_learning_rate", c.bc_learning_rate, "must be > 0");
  if (c.bc_dagger_rounds < 0) bad("bc_dagger_rounds", c.bc_dagger_rounds, "must be >= 0");
  if (!c.bc_labels.empty()) {
    if (c.goal_max_moves == 0) bad("bc_labels", c.bc_labels, "needs goal actions (goal_max_moves > 0)");
    if (c.bc_steps != 0) bad("bc_labels", c.bc_labels, "and bc_steps > 0 are two warm starts; set one");
    if (c.bc_dagger_rounds != 0) bad("bc_labels", c.bc_labels, "has no DAgger rounds (set bc_dagger_rounds: 0)");
  }
  if (!(c.bc_label_temperature > 0.0)) bad("bc_label_temperature", c.bc_label_temperature, "must be > 0");
  if (!(c.bc_label_margin >= 0.0)) bad("bc_label_margin", c.bc_label_margin, "must be >= 0");
  if (c.threads < 1 || c.threads > 64) bad("threads", c.threads, "is outside 1..64");
  if (c.checkpoint_every < 0) bad("checkpoint_every", c.checkpoint_every, "must be >= 0");
  if (c.keep_checkpoints < 1) bad("keep_checkpoints", c.keep_checkpoints, "must be >= 1");
  // The simulator and observation validate their own parts with their own messages.
  sim::validate_env_config(vec_env_config(c, 1, 0).env);
  sim::validate_observation_config(vec_env_config(c, 1, 0).observation);
}

rl::VecEnvConfig vec_env_config(const PpoConfig& c, int num_envs, std::uint64_t seed) {
  rl::VecEnvConfig v;
  v.env.target_exposure = c.target_exposure;
  v.env.max_steps = c.max_steps;
  v.env.collision_penalty = c.collision_penalty;
  v.env.exposure_reward_scale = c.exposure_reward_scale;
  v.env.exposure_reward_linear = c.exposure_reward_linear;
  v.env.exposure_reward_integral = c.exposure_reward_integral;
  v.observation.window = c.obs_window;
  v.observation.output = c.obs_output;
  v.observation.pooling = sim::parse_pooling(c.obs_pooling);
  v.observation.global_window = c.obs_global_window;
  v.observation.global_pooling = sim::parse_pooling(c.obs_global_pooling);
  v.num_envs = num_envs;
  v.seed = seed;
  v.random_start = c.random_start;
  v.threads = c.env_threads;
  const planning::FrontierConfig planner = hint_planner_config(c);
  v.goal_actions.max_moves = c.goal_max_moves;
  v.goal_actions.ranking = planner;
  v.goal_actions.lambdas = goal_lambdas(c);
  v.observation.goal_channels = v.goal_actions.enabled() ? rl::kGoalActions : 0;
  if (c.frontier_prior > 0.0F && !v.goal_actions.enabled()) {  // with goal actions the hint is action 0
    v.hint_planner = [planner] { return std::make_unique<planning::FrontierPlanner>(planner); };
  }
  if (!c.predictor.empty()) {
    v.prediction = [path = c.predictor, delta_free = c.predictor_delta_free,
                    delta_obstacle = c.predictor_delta_obstacle, every = c.predict_every_cells] {
      // One network per env: a Predictor is not thread-safe, and the envs step on several threads.
      auto predictor = std::make_shared<predict::Predictor>(predict::Predictor::load(path, 1));
      predictor->set_thresholds(prediction_thresholds(predictor->thresholds(), delta_free, delta_obstacle));
      return std::make_unique<predict::SynthesizedView>(
          [predictor](std::span<const std::uint8_t> cells, int width, int height)
              -> std::optional<std::vector<std::uint8_t>> { return predictor->synthesize(cells, width, height); },
          every, "ppo+pred");
    };
    v.prediction_as_prior = c.predictor_use == "prior";
  }
  if (c.endgame_fraction > 0.0) {
    v.endgame.fraction = c.endgame_fraction;
    v.endgame.min_exposure = c.endgame_min_exposure;
    v.endgame.max_exposure = c.endgame_max_exposure;
    v.endgame.teacher = [env = v.env, planner](const Map& map) { return frontier_moves(map, env, planner); };
  }
  return v;
}

}  // namespace surveyor::learner
