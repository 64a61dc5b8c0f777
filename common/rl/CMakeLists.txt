add_library(surveyor_rl STATIC gae.cpp goal_actions.cpp goal_headroom.cpp goal_label_file.cpp vec_env.cpp rollout.cpp policy.cpp rollout_worker.cpp)
surveyor_target_defaults(surveyor_rl)
target_link_libraries(surveyor_rl PUBLIC surveyor_sim surveyor_models surveyor_planning surveyor_predict)
target_link_libraries(surveyor_common INTERFACE surveyor_rl)
