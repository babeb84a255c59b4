find_package(nlohmann_json 3 REQUIRED)
swarm_add_gtest(cli_swarm_sim_test
  SOURCES swarm_sim_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS quick)
# The tests run the real binary.
add_dependencies(cli_swarm_sim_test swarm)
swarm_add_gtest(cli_programs_test
  SOURCES programs_test.cpp
  LIBS swarm::launch
  LABELS quick)
add_dependencies(cli_programs_test swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder
                 swarm-view)
swarm_add_gtest(cli_swarm_scenario_test
  SOURCES swarm_scenario_test.cpp
  LIBS swarm::scenario
  LABELS quick)
add_dependencies(cli_swarm_scenario_test swarm)
