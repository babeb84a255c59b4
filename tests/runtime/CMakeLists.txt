# swarm::runtime pieces that need no process of their own. DDS domains 81-89 (loopback).
swarm_add_gtest(runtime_test
  SOURCES peer_watch_test.cpp kit_test.cpp estop_test.cpp command_origin_test.cpp
          live_update_test.cpp
  LIBS swarm::runtime swarm::launch swarm::scenario
  LABELS quick
  TIMEOUT 60)

# The secured domain's access policy, as data and as enforced by Cyclone's DDS Security
# plugins (keys made by the test). DDS domains 60-61.
swarm_add_gtest(access_policy_test
  SOURCES access_policy_test.cpp
  LIBS swarm::runtime swarm::scenario
  LABELS quick
  TIMEOUT 120)
