# swarm::config: checked reading of every swarm YAML file (scenarios, mocap bridge, drivers,
# deployments) with "FILE:LINE:COL: FIELD = VALUE: problem" errors, and robot id lists as flags
# and files give them.
find_package(yaml-cpp REQUIRED)
add_library(swarm_config src/yaml_reader.cpp src/robot_ids.cpp)
add_library(swarm::config ALIAS swarm_config)
target_include_directories(swarm_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_config PUBLIC yaml-cpp)
target_compile_features(swarm_config PUBLIC cxx_std_20)
