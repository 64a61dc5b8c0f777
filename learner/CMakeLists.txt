# surveyor_learner: PPO (config, loss, optimiser, update), the local trainer and checkpoints.
add_library(surveyor_learner STATIC
  ppo_config.cpp ppo_learner.cpp checkpoint.cpp metrics_log.cpp local_trainer.cpp policy_planner.cpp imitation.cpp
  policy_start.cpp predictor_trainer.cpp)
surveyor_target_defaults(surveyor_learner)
target_link_libraries(surveyor_learner PUBLIC surveyor_rl surveyor_planning surveyor_predict surveyor_util)

# surveyor_distributed: the distributed learner (over DDS), its config, chunk intake and the RL <-> wire
# conversion the actors share; surveyor-learner is its thin main.
add_library(surveyor_distributed STATIC distributed_config.cpp wire_conversion.cpp chunk_intake.cpp distributed_learner.cpp)
surveyor_target_defaults(surveyor_distributed)
target_link_libraries(surveyor_distributed PUBLIC surveyor_learner surveyor_dds surveyor_wire)

add_executable(surveyor-learner learner_main.cpp)
surveyor_target_defaults(surveyor-learner)
target_link_libraries(surveyor-learner PRIVATE surveyor_distributed surveyor_maps CLI11::CLI11)
