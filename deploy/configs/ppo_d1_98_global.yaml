# PPO on d1 training maps (seed 1, 2000 maps) at 98% exposure with a second, global observation channel:
# the 64 x 64 full-resolution crop (channel 0) plus a 128 x 128 crop mean-pooled to 64 x 64 (channel 1),
# which shows the whole d1 building from anywhere (docs/RESULTS.md, "Observation encodings").
# surveyor maps generate --kind d1 --count 2000 --seed 1 --out out/d1_train.mapset
# surveyor train --local --maps out/d1_train.mapset --config deploy/configs/ppo_d1_98_global.yaml --run-dir out/runs/ppo_d1_98_global
target_exposure: 0.98
exposure_reward_scale: 10.0  # d
exposure_reward_linear: 0.1  # w: reward d * n_new * (E^4 + w)
collision_penalty: 2.0
reward_scale: 0.005
clip_vloss: false
bc_steps: 100000              # imitation warm start: frontier-planner demonstrations before PPO
bc_epochs: 30
bc_dagger_rounds: 2           # then two DAgger rounds (policy-driven states labelled by the frontier planner)
obs_window: 64                # channel 0: full-resolution crop
obs_global_window: 128        # channel 1: 128 x 128 crop, mean-pooled 2x
obs_global_pooling: mean
num_envs: 16
num_steps: 128
total_env_steps: 4000000
learning_rate: 0.00025
ent_coef: 0.01
threads: 1
checkpoint_every: 10
