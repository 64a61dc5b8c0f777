# surveyor_actors: the distributed rollout worker; surveyor-actor is its thin main.
add_library(surveyor_actors STATIC actor.cpp)
surveyor_target_defaults(surveyor_actors)
target_link_libraries(surveyor_actors PUBLIC surveyor_distributed surveyor_maps)

add_executable(surveyor-actor actor_main.cpp)
surveyor_target_defaults(surveyor-actor)
target_link_libraries(surveyor-actor PRIVATE surveyor_actors CLI11::CLI11)
