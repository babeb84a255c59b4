# swarm::dds: a thin RAII layer over the Cyclone DDS C API (no C++ binding ships in Debian).
# Generic over the idlc-generated C types; knows no message type or topic of the runtime.
find_package(CycloneDDS REQUIRED)

add_library(swarm_dds
  src/config.cpp
  src/entity.cpp
  src/error.cpp
  src/listener.cpp
  src/pubsub.cpp
  src/qos.cpp
  src/ros2.cpp
  src/waitset.cpp
)
add_library(swarm::dds ALIAS swarm_dds)
target_include_directories(swarm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_dds PUBLIC CycloneDDS::ddsc)
target_compile_features(swarm_dds PUBLIC cxx_std_20)
