# PPO on d1 training maps (seed 1, 2000 maps) at 98% exposure: the run behind deploy/models/wip/ppo_d1_98_local64 (docs/RESULTS.md).
# surveyor maps generate --kind d1 --count 2000 --seed 1 --out out/d1_train.mapset
# surveyor train --local --maps out/d1_train.mapset --config deploy/configs/ppo_d1_98.yaml --run-dir out/runs/ppo_d1_98
target_exposure: 0.98
exposure_reward_scale: 10.0  # d
exposure_reward_linear: 0.1  # w: reward d * n_new * (E^4 + w); with the paper's w = 0 PPO learnt only to avoid walls (docs/RESULTS.md)
collision_penalty: 2.0
reward_scale: 0.005         # PPO sees reward * 0.005: about 0.06 for a step exposing 12 cells early, up to 0.5 near the target
clip_vloss: false           # value clipping at clip_coef slows the critic on returns of this size
bc_steps: 100000              # imitation warm start: frontier-planner demonstrations before PPO (learner/imitation.hpp)
bc_epochs: 30                 # behaviour cloning at bc_learning_rate 1e-3
obs_window: 64                # full-resolution 64 x 64 crop: learns >2x faster than 128 -> 64 max-pooled (docs/RESULTS.md)
num_envs: 16
num_steps: 128
total_env_steps: 4000000
learning_rate: 0.00025
ent_coef: 0.01
threads: 1  # two runs (98% and 85%) share the 2 cores
checkpoint_every: 10
