# swarm::runtime pieces that need no process of their own. DDS domains 81 and 83-89 (loopback).
swarm_add_gtest(runtime_test
  SOURCES peer_watch_test.cpp kit_test.cpp estop_test.cpp
  LIBS swarm::runtime swarm::launch
  LABELS quick
  TIMEOUT 60)
