# What the runtime processes share (the process kit): the Bus and the topics' QoS, wire checks,
# pose intake, the readiness handshake, the world's link, the run's end, options, logging,
# signals, clocks and the shared main. Each header does one job, so touching one rebuilds only
# its users.
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
add_library(swarm_runtime
  src/access_policy.cpp
  src/bus.cpp
  src/command_origin.cpp
  src/clock.cpp
  src/estop.cpp
  src/latency_histogram.cpp
  src/live_update.cpp
  src/options.cpp
  src/peer_watch.cpp
  src/pose_intake.cpp
  src/process_main.cpp
  src/rate_limited.cpp
  src/ready.cpp
  src/run_end.cpp
  src/scenario_source.cpp
  src/security_config.cpp
  src/signals.cpp
  src/topics.cpp
  src/wire.cpp
  src/world_link.cpp
)
add_library(swarm::runtime ALIAS swarm_runtime)
target_include_directories(swarm_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_runtime
  PUBLIC swarm::core swarm::dds swarm::idl swarm::security swarm::config CLI11::CLI11
  PRIVATE swarm::scenario spdlog::spdlog)
