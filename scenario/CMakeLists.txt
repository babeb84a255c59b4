# Scenario files: YAML -> validated swarm::Scenario, on the shared checked reader (config/).
add_library(swarm_scenario
  src/load.cpp
  src/generate.cpp
)
add_library(swarm::scenario ALIAS swarm_scenario)
target_include_directories(swarm_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_scenario PUBLIC swarm::core swarm::config)
