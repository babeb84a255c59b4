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
