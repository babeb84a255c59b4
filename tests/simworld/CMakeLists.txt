# swarm-simworld: the World class in-process and the real binary. DDS domains 119-129.
swarm_add_gtest(simworld_test
  SOURCES simworld_test.cpp
  LIBS swarm::simworld_world swarm::sim swarm::scenario swarm::runtime swarm::launch
  LABELS quick
  TIMEOUT 90)
add_dependencies(simworld_test swarm-simworld swarm-coordinator)
