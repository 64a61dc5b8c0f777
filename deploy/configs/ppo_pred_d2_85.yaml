# ppo+pred on d2 training maps (seed 1, 1800 maps: the d2 predictor's) at 85% exposure: the paper's
# model-based mode, as deploy/configs/ppo_pred_d1_85.yaml. The policy plans on the synthesised map of the
# shipped d2 predictor in the goal action space, the prior on action 0, so the untrained greedy policy is
# frontier+pred. δs: the pair tune-predictor --planning chose on the d2 tuning maps (seed 100) for 85%
# (docs/RESULTS.md, "δs tuned for planning on d2").
# surveyor maps generate --kind d2 --count 1800 --seed 1 --out out/d2_train.mapset
# surveyor train --local --maps out/d2_train.mapset --config deploy/configs/ppo_pred_d2_85.yaml --run-dir out/runs/ppo_pred_d2_85
target_exposure: 0.85
predictor: deploy/models/predictor_d2.safetensors
predictor_delta_free: 0.93
predictor_delta_obstacle: 0.95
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
