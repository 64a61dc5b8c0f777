# PPO on d1 training maps (seed 1, 2000 maps) at 98% exposure in the goal action space: each action is one
# of the frontier planner's 8 ranked goals (action 0: follow the planner until its best goal changes; 1-7:
# walk to that goal, at most goal_max_moves moves), with the action prior on action 0, so the untrained
# greedy policy is the planner and PPO learns where heading elsewhere pays (common/rl/goal_actions.hpp).
# An env step here is a decision (several moves); episode lengths and steps-to-target count moves.
# surveyor maps generate --kind d1 --count 2000 --seed 1 --out out/d1_train.mapset
# surveyor train --local --maps out/d1_train.mapset --config deploy/configs/ppo_d1_98_goals.yaml --run-dir out/runs/ppo_d1_98_goals
target_exposure: 0.98
exposure_reward_scale: 10.0  # d
exposure_reward_linear: 0.1  # w: reward d * n_new * (E^4 + w)
collision_penalty: 2.0
reward_scale: 0.005
clip_vloss: false
goal_max_moves: 16           # a goal of rank 1-7 is walked to for at most 16 moves
frontier_prior: 4.0          # action 0 has probability e^4 / (e^4 + 7) = 88.6% at initialisation
planner_tour_weight: 0       # the planner these policies were trained around (no tour weight); delete for today's default
prior_kl_coef: 0.1
env_threads: 2
obs_window: 64               # channel 0: full-resolution crop
obs_global_window: 128       # channel 1: 128 x 128 crop, mean-pooled 2x; channels 2-9: the goals' paths
obs_global_pooling: mean
num_envs: 16
num_steps: 64
total_env_steps: 400000
learning_rate: 0.00025
ent_coef: 0.0
threads: 2
checkpoint_every: 10
