# common/models: the paper's two networks (actor-critic, map predictor) on common/nn, and their checkpoints.
add_library(surveyor_models STATIC
  actor_critic.cpp
  map_predictor.cpp
  model_io.cpp)
surveyor_target_defaults(surveyor_models)
target_link_libraries(surveyor_models PUBLIC surveyor_nn)
target_link_libraries(surveyor_common INTERFACE surveyor_models)
