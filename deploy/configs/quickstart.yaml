# The main job's short distributed run (tools/quickstart.sh): imitation warm start + PPO at 85% exposure,
# a few minutes on 2 cores. A demonstration of the pipeline, not a trained policy (docs/RESULTS.md has those).
target_exposure: 0.85
exposure_reward_scale: 10.0  # d
exposure_reward_linear: 0.1  # w: reward d * n_new * (E^4 + w)
collision_penalty: 2.0
reward_scale: 0.005
clip_vloss: false
bc_steps: 20000              # frontier-planner demonstrations, cloned by the learner before PPO starts
bc_epochs: 10
obs_window: 64
num_envs: 16
num_steps: 128
total_env_steps: 65536       # 32 PPO updates
learning_rate: 0.00025
ent_coef: 0.01
threads: 1
checkpoint_every: 8
