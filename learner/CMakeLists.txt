# surveyor_learner: PPO (config, loss, optimiser, update), the local trainer and checkpoints.
add_library(surveyor_learner STATIC
  ppo_config.cpp ppo_learner.cpp checkpoint.cpp metrics_log.cpp local_trainer.cpp policy_planner.cpp imitation.cpp)
surveyor_target_defaults(surveyor_learner)
target_link_libraries(surveyor_learner PUBLIC surveyor_rl surveyor_planning surveyor_util)
