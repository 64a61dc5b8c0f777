# IDL topics. idlc_generate makes an INTERFACE target whose generated .c would compile into every consumer;
# it is linked PRIVATE into the one static library surveyor_proto, which compiles it once and exports the
# generated headers (as SYSTEM, so the project's warnings skip generated code). Only common/wire includes them.
idlc_generate(TARGET surveyor_idl
  FILES weights.idl trajectory.idl status.idl predict.idl
  WARNINGS no-implicit-extensibility)

add_library(surveyor_proto STATIC)
target_link_libraries(surveyor_proto PRIVATE surveyor_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(surveyor_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
