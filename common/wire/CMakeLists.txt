# common/wire: message structs, conversion to/from the idlc-generated C types, validation, observation codec.
add_library(surveyor_wire STATIC messages.cpp topics.cpp validation.cpp observation_codec.cpp checksum.cpp)
surveyor_target_defaults(surveyor_wire)
# surveyor_proto is PRIVATE: the generated headers stay inside this library (topics.cpp).
target_link_libraries(surveyor_wire PUBLIC CycloneDDS::ddsc PRIVATE surveyor_proto ZLIB::ZLIB)
target_link_libraries(surveyor_common INTERFACE surveyor_wire)
