# swarm-coordinator: the real binary, and the Coordinator class in-process, against pose frames
# published by the test. DDS domains 130-139.
swarm_add_gtest(coordinator_test
  SOURCES coordinator_test.cpp
  LIBS swarm::coordinator_loop swarm::runtime swarm::scenario swarm::core swarm::launch swarm::sim
  LABELS quick
  TIMEOUT 90)
add_dependencies(coordinator_test swarm-coordinator)
