surveyor_add_test(test_learner SOURCES ppo_learner_test.cpp local_trainer_test.cpp imitation_test.cpp policy_planner_test.cpp
                  endgame_test.cpp predictor_trainer_test.cpp action_prior_test.cpp goal_actions_test.cpp goal_labels_test.cpp
                  prediction_loop_test.cpp shipped_configs_test.cpp
                  LIBS surveyor_learner surveyor_maps)
# Distributed learner + actors: unit tests of the pieces and multi-process runs of the real executables.
surveyor_add_test(test_distributed SOURCES distributed_intake_test.cpp distributed_train_test.cpp
                  LIBS surveyor_distributed surveyor_maps)
add_dependencies(test_distributed surveyor-learner surveyor-actor)
