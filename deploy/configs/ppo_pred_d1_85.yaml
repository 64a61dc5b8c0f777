# ppo+pred on d1 training maps (seed 1, 2000 maps) at 85% exposure: the paper's model-based mode. The
# policy plans on the synthesised map of the shipped d1 predictor (predict::SynthesizedView: the thresholded
# prediction under the observation), in the goal action space (the frontier planner's 8 ranked goals on that
# map, the prior on action 0), so the untrained greedy policy is frontier+pred; episodes end, and are
# rewarded, on the exposure with prediction (decided building cells). δs: the pair tune-predictor --planning
# chose on the d1 tuning maps (seed 100) for 85% (docs/RESULTS.md, "frontier+pred against frontier").
# surveyor maps generate --kind d1 --count 2000 --seed 1 --out out/d1_train.mapset
# surveyor train --local --maps out/d1_train.mapset --config deploy/configs/ppo_pred_d1_85.yaml --run-dir out/runs/ppo_pred_d1_85
target_exposure: 0.85
predictor: deploy/models/predictor_d1.safetensors
predictor_delta_free: 0.9
predictor_delta_obstacle: 0.85
exposure_reward_scale: 10.0  # d
exposure_reward_linear: 0.1  # w: reward d * n_new * (E^4 + w), n_new and E with prediction
collision_penalty: 2.0
reward_scale: 0.005
clip_vloss: false
goal_max_moves: 16           # a goal of rank 1-7 is walked to for at most 16 moves
frontier_prior: 4.0          # action 0 has probability e^4 / (e^4 + 7) = 88.6% at initialisation
planner_tour_weight: 0       # the planner these policies were trained around (no tour weight); delete for today's default
prior_kl_coef: 0.1
env_threads: 2
obs_window: 64               # channel 0: full-resolution crop of the synthesised map
obs_global_window: 128       # channel 1: 128 x 128 crop, mean-pooled 2x; channels 2-9: the goals' paths
obs_global_pooling: mean
num_envs: 16
num_steps: 32
total_env_steps: 300000
learning_rate: 0.00025
ent_coef: 0.0
threads: 2
checkpoint_every: 10
