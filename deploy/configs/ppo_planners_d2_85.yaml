# PPO over planner actions on d2 training maps (seed 1, 1800 maps: the d2 predictor's) at 85% exposure: the shipped
# ppo_d2_85.safetensors (deploy/models/README.md; docs/RESULTS.md, "Planner actions from a uniform start").
# Each action is a planner that drives the next 32 moves: action 0 is frontier+prior at the frontier
# planner's lambda 0.3 (with its end game), actions 1-7 the same planner at the goal_lambdas. No prior, so
# the untrained policy draws the eight about uniformly. The reward is the steps alone (exposure_reward_scale
# 0, gamma 1: the return is minus the moves to the target) and the advantages are Monte Carlo (gae_lambda 1),
# so nothing but the steps ranks the actions and no value error biases them.
# surveyor maps generate --kind d2 --count 1800 --seed 1 --out out/d2_train.mapset
# surveyor train --local --maps out/d2_train.mapset --config deploy/configs/ppo_planners_d2_85.yaml --run-dir out/runs/ppo_planners_d2_85
target_exposure: 0.85
predictor: deploy/models/predictor_d2.safetensors
predictor_use: prior          # the observed map; the predicted obstacles stop the planners' gain rays (frontier+prior)
predictor_delta_free: 0.93
predictor_delta_obstacle: 0.3 # frontier+prior's tuned δ_obstacle for d2 at 85% (docs/RESULTS.md, "frontier+prior")
exposure_reward_scale: 0.0    # d = 0: -1 per move is the whole reward
exposure_reward_linear: 0.1   # (no effect while d = 0)
collision_penalty: 2.0        # (the planners never collide)
reward_scale: 0.005
gamma: 1.0
gae_lambda: 1.0
clip_vloss: false
goal_max_moves: 32
goal_lambdas: 0.05,0.1,0.15,0.2,0.45,0.7,1
planner_lambda: 0.3
planner_tour_weight: 0.03
frontier_prior: 0.0
prior_kl_coef: 0.0
env_threads: 2
obs_window: 64               # channel 0: full-resolution crop of the observed map
obs_global_window: 128       # channel 1: 128 x 128 crop, mean-pooled 2x; channels 2-9: the planners' goal paths
obs_global_pooling: mean
num_envs: 16
num_steps: 32
total_env_steps: 60000
learning_rate: 0.00025
ent_coef: 0.0
threads: 2
checkpoint_every: 10
