surveyor_add_test(test_models
  SOURCES
    actor_critic_test.cpp
    map_predictor_test.cpp
  LIBS surveyor_models)
