# PPO on d1 training maps (seed 1, 2000 maps) at 98% exposure, as a residual on the frontier planner: the
# frontier planner's move gets `frontier_prior` added to its logit in every state (rl::Policy, action prior),
# so the untrained policy is the planner (greedy) and PPO learns where deviating from it pays.
# Tried 2026-12-17: two runs (ent_coef 0.01 and 0) drifted off the prior within 0.7M steps (docs/RESULTS.md,
# "A residual on the frontier planner"); kept as the starting point of the next try (a KL penalty to the prior).
# Observation: the 64 x 64 full-resolution crop plus the 128 x 128 crop mean-pooled to 64 x 64.
# surveyor maps generate --kind d1 --count 2000 --seed 1 --out out/d1_train.mapset
# surveyor train --local --maps out/d1_train.mapset --config deploy/configs/ppo_d1_98_prior.yaml --run-dir out/runs/ppo_d1_98_prior
target_exposure: 0.98
exposure_reward_scale: 10.0  # d
exposure_reward_linear: 0.1  # w: reward d * n_new * (E^4 + w)
collision_penalty: 2.0
reward_scale: 0.005
clip_vloss: false
frontier_prior: 5.0          # the planner's move has probability e^5 / (e^5 + 7) = 95.5% at initialisation
planner_tour_weight: 0       # the planner these policies were trained around (no tour weight); delete for today's default
env_threads: 2               # the hint planner costs ~1 ms a step: step the envs on both cores
obs_window: 64               # channel 0: full-resolution crop
obs_global_window: 128       # channel 1: 128 x 128 crop, mean-pooled 2x
obs_global_pooling: mean
num_envs: 16
num_steps: 128
total_env_steps: 2000000
learning_rate: 0.00025
ent_coef: 0.0                  # the prior explores (4.5% off-planner moves); a bonus of 0.01 drove the policy off it
                               # (entropy 0.27 -> 0.6, training success 87% -> 70% in 660k steps)
threads: 2
checkpoint_every: 10
