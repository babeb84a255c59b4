find_package(nlohmann_json 3 REQUIRED)
swarm_add_gtest(sim_runner_test
  SOURCES runner_test.cpp
  LIBS swarm::sim swarm::scenario
  LABELS quick)
swarm_add_gtest(sim_theorem_test
  SOURCES theorem_test.cpp
  LIBS swarm::sim swarm::scenario
  LABELS quick)
swarm_add_gtest(sim_saturation_test
  SOURCES saturation_test.cpp
  LIBS swarm::sim swarm::scenario
  LABELS quick)
swarm_add_gtest(sim_record_test
  SOURCES record_test.cpp
  LIBS swarm::sim nlohmann_json::nlohmann_json
  LABELS quick)
swarm_add_gtest(sim_schedule_test
  SOURCES schedule_test.cpp
  LIBS swarm::sim swarm::scenario
  LABELS quick)
