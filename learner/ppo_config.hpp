#pragma once
// Every setting of a PPO training run, local or distributed. One table (ppo_config_table) is the CLI's
// --key=value overrides, the --config YAML file, the startup log and the JSON stored in checkpoints.
// Defaults start from CleanRL's PPO (Atari) and were changed only where measured (docs/RESULTS.md).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/planning/frontier_planner.hpp"
#include "common/predict/threshold.hpp"
#include "common/rl/policy.hpp"
#include "common/rl/vec_env.hpp"
#include "common/util/config_table.hpp"

namespace surveyor::learner {

struct PpoConfig {
  // Task and observation.
  double target_exposure = 0.98;        // episode succeeds at this exposure
  int max_steps = 400;                  // episode step limit
  float collision_penalty = 2.0F;       // l of the paper's reward
  float exposure_reward_scale = 0.1F;   // d of the paper's reward
  float exposure_reward_linear = 0.0F;  // w: reward d * n_new * (E^4 + w); 0 = the paper's (common/sim/mapping_env.hpp)
  bool exposure_reward_integral = false;  // the exposure term as a potential up to the target (false = the paper's)
  int obs_window = 128;                   // agent-centred crop side, cells
  int obs_output = 64;                    // network input side, pixels (window / output = pooling factor)
  std::string obs_pooling = "max";        // max | mean
  int obs_global_window = 0;  // second channel: this crop pooled to obs_output (0 = one channel, the paper's)
  std::string obs_global_pooling = "mean";  // pooling of the global channel: max | mean
  float obs_scale = 1.0F / 30.0F;           // network input = cell value * obs_scale (obstacle 1, unknown 0.5)
  bool random_start = true;                 // training episodes start on a random free cell
  // End-game starts (rl::EndgameStarts): this fraction of the training episodes begins where the frontier
  // planner, from the map's start, reached an exposure in [endgame_min_exposure, endgame_max_exposure].
  double endgame_fraction = 0.0;  // 0 = off (the paper's episodes)
  double endgame_min_exposure = 0.8;
  double endgame_max_exposure = 0.95;
  // Action prior (rl::Policy): this weight is added to the logit of the frontier planner's move in every
  // state, so the network learns a residual on the baseline planner. 0 = off (the paper's policy).
  float frontier_prior = 0.0F;
  float prior_kl_coef = 0.0F;  // loss += this * KL(pi || prior): keeps the residual small unless it pays
  // Goal action space (common/rl/goal_actions.hpp): > 0 makes the 8 actions the frontier planner's 8 best
  // goals, each decision carried out for at most this many moves, with 8 goal-path channels in the image
  // (an env step, a rollout transition and total_env_steps then count decisions; episode lengths count
  // moves). With frontier_prior the prior is on action 0, the planner's own goal. 0 = moves (the paper's).
  int goal_max_moves = 0;
  // Planner actions instead of ranks (goal actions only; rl::GoalActionConfig::lambdas): 7 comma-separated
  // lambdas; action 0 lets the ranking planner (planner_lambda, with its end game) drive the next
  // goal_max_moves moves, action k the same planner with the k-th lambda and no end game. "" = ranks.
  std::string goal_lambdas;
  // Prediction in the loop (ppo+pred, the paper's model-based mode; goal actions only): the policy plans on
  // the synthesised map of this map-predictor checkpoint (rl::VecEnvConfig::prediction), and the target,
  // the reward and the episode stats use the exposure with prediction. "" = off.
  std::string predictor;
  double predictor_delta_free = -1.0;      // δ_free of the synthesised map (-1: the predictor checkpoint's)
  double predictor_delta_obstacle = -1.0;  // δ_obstacle (-1: the predictor checkpoint's)
  int predict_every_cells = 1;             // re-run the predictor after this many newly observed cells
  // How the predictor is used: "map", plan on the synthesised map and count its decided cells as explored
  // (above); "prior", as frontier+prior does (rl::VecEnvConfig::prediction_as_prior): the policy sees and
  // is judged on the observed map, and only the goals' ranking sees the predicted obstacles.
  std::string predictor_use = "map";
  // The frontier planner the policy is built around (hint_planner_config): it ranks the goal actions, gives
  // the prior's hint and drives the demonstrations and end-game starts. It is the planner's defaults but for
  // the tour weight and lambda, kept here so a checkpoint ranks goals as it was trained even after the
  // planner's default changes; checkpoints older than the tour-weight field were trained with 0
  // (learner/checkpoint.hpp), those older than planner_lambda with 0.3, its default.
  double planner_tour_weight = planning::FrontierConfig{}.tour_weight;
  double planner_lambda = planning::FrontierConfig{}.lambda;

  int env_threads = 1;  // threads stepping the training envs (and their hint planners); results do not depend on it
  // Rollouts.
  int num_envs = 16;                         // environments stepped together (per actor in distributed mode)
  int num_steps = 128;                       // rollout length per env per update
  std::int64_t total_env_steps = 2'000'000;  // training budget
  std::uint64_t seed = 1;                    // one seed for weights, sampling and env choice
  // PPO.
  double learning_rate = 2.5e-4;  // Adam step size (annealed linearly to 0 when anneal_lr)
  bool anneal_lr = true;          // linear learning-rate annealing over total_env_steps
  float gamma = 0.99F;            // discount per move (a goal decision of k moves: gamma^k)
  float gae_lambda = 0.95F;       // GAE lambda (per transition: a move, or a goal decision)
  int num_minibatches = 4;        // minibatches per epoch
  int update_epochs = 4;          // passes over each rollout
  bool norm_adv = true;           // normalise advantages per minibatch
  float clip_coef = 0.1F;         // surrogate clipping
  bool clip_vloss = true;         // clip the value loss as CleanRL does
  float ent_coef = 0.01F;         // entropy bonus
  float vf_coef = 0.5F;           // value-loss weight
  float max_grad_norm = 0.5F;     // global gradient-norm clip
  float reward_scale = 0.05F;     // PPO sees reward * reward_scale (the env's reward is the paper's)
  // Imitation warm start (learner/imitation.hpp): 0 = PPO from a random policy, as the paper.
  std::int64_t bc_steps = 0;       // env steps of frontier-planner demonstrations before PPO
  int bc_epochs = 4;               // behaviour-cloning passes over them
  double bc_learning_rate = 1e-3;  // Adam step size of behaviour cloning
  int bc_dagger_rounds = 0;        // DAgger rounds after cloning, bc_steps policy-driven steps each
  // Cloning the rollout-improved planner instead (goal actions only): a `surveyor goal-labels` file whose
  // states are fitted to a soft target over the 8 ranks, p_k ~ exp(-(cost_k - min cost) / temperature),
  // cost_k = the episode's steps with rank k (rank 0 credited bc_label_margin steps, so a deviation must
  // save more than that to be preferred; a failed episode costs max_steps + 1000 * its exposure deficit).
  std::string bc_labels;              // "" = off; else bc_steps must be 0
  double bc_label_temperature = 2.0;  // steps; > 0
  double bc_label_margin = 1.0;       // steps; >= 0
  bool bc_label_symmetries = false;   // fit each state under a random flip / quarter turn of its image
  // Engineering.
  int threads = 2;                 // NN threads of the learner
  int checkpoint_every = 20;       // updates between checkpoints (0 = only at the end)
  int keep_checkpoints = 3;        // periodic checkpoints kept on disk
  double log_every_seconds = 5.0;  // progress-line period

  [[nodiscard]] int batch_size() const { return num_envs * num_steps; }
  [[nodiscard]] int minibatch_size() const { return batch_size() / num_minibatches; }
  [[nodiscard]] std::int64_t num_updates() const { return total_env_steps / batch_size(); }
};

// config.goal_lambdas as numbers (empty for ""); throws std::invalid_argument naming the field for text that
// is not comma-separated finite numbers.
[[nodiscard]] std::vector<double> goal_lambdas(const PpoConfig& config);
// The table over `config`'s fields (the config must outlive it).
[[nodiscard]] ConfigTable ppo_config_table(PpoConfig& config);
// Throws std::invalid_argument naming the first field whose value is out of range.
void validate(const PpoConfig& config);
// The moves of a frontier planner with `planner` settings from map.start until its episode ends (the end-game
// starts' teacher).
[[nodiscard]] std::vector<std::uint8_t> frontier_moves(const Map& map, const sim::EnvConfig& env_config,
                                                       const planning::FrontierConfig& planner);
// A predictor checkpoint's δs with the config's overrides (a δ of -1 keeps the checkpoint's).
[[nodiscard]] predict::Thresholds prediction_thresholds(predict::Thresholds checkpoint, double delta_free,
                                                        double delta_obstacle);
// The settings of the frontier planner whose move is the action prior's hint (frontier_prior) and whose goals
// the goal action space ranks: one place, so training (vec_env_config) and evaluation (PolicyPlanner, via
// the policy's GoalActionConfig) use the same planner: the planner's defaults with config.planner_tour_weight
// and config.planner_lambda.
[[nodiscard]] planning::FrontierConfig hint_planner_config(const PpoConfig& config);
// The policy a PPO config implies around `network`: its observation settings and action prior.
[[nodiscard]] std::unique_ptr<rl::Policy> make_policy(std::unique_ptr<models::ActorCritic> network,
                                                      const PpoConfig& config);
// The simulator / vector-env settings a PPO config implies (with endgame_fraction > 0, the teacher too; with
// frontier_prior > 0, the frontier planner as the hint planner).
[[nodiscard]] rl::VecEnvConfig vec_env_config(const PpoConfig& config, int num_envs, std::uint64_t seed);

}  // namespace surveyor::learner
