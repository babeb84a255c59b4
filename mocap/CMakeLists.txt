# swarm-mocap: the motion-capture bridge (VRPN client and/or reader of ROS 2 PoseStamped,
# RigidBodies or NamedPoseArray -> swarm/pose, or a recorded log.csv or run.mcap replayed), in
# place of simworld.
# The library holds the pure parts (wire format, config, frame mapping, staleness), the VRPN
# connection (its socket, the handshake), the frame publisher and the bridge loop; main.cpp only parses options and publishes.
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
add_library(swarm_mocap src/vrpn.cpp src/config.cpp src/socket.cpp src/vrpn_connection.cpp
                        src/body_table.cpp src/bridge.cpp src/drop_log.cpp src/ros2_source.cpp
                        src/replay.cpp)
add_library(swarm::mocap ALIAS swarm_mocap)
target_include_directories(swarm_mocap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_mocap PUBLIC swarm::config swarm::core swarm::dds swarm::idl
                                         swarm::runtime
                                  PRIVATE swarm::runlog_run spdlog::spdlog)

add_executable(swarm-mocap src/main.cpp)
target_link_libraries(swarm-mocap PRIVATE swarm_mocap swarm::runtime swarm::dds swarm::scenario spdlog::spdlog
                                          CLI11::CLI11)
