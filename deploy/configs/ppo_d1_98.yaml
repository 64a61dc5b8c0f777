# PPO on d1 training maps (seed 1, 2000 maps) at 98% exposure: the run behind deploy/models/ppo_d1_98.
# surveyor maps generate --kind d1 --count 2000 --seed 1 --out out/d1_train.mapset
# surveyor train --local --maps out/d1_train.mapset --config deploy/configs/ppo_d1_98.yaml --run-dir out/runs/ppo_d1_98
target_exposure: 0.98
exposure_reward_scale: 1.0   # d: makes the exposure term comparable to the -1 step cost over an episode
collision_penalty: 2.0
reward_scale: 0.02
num_envs: 16
num_steps: 128
total_env_steps: 4000000
learning_rate: 0.00025
ent_coef: 0.01
threads: 1  # two runs (98% and 85%) share the 2 cores
checkpoint_every: 10
