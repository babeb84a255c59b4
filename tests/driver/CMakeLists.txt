# swarm-driver: the gate, the Open Interface bytes, the Twist mapping and the config in-process
# (quick); the real binary against a fake Create on a pseudo-terminal and a plain DDS cmd_vel
# reader (integration), and the emergency stop (swarm estop). DDS domains 210-218 and 60-63
# (driver_process_test.cpp).
swarm_add_gtest(driver_unit_test
  SOURCES driver_unit_test.cpp
  LIBS swarm::driver
  LABELS quick)
swarm_add_gtest(driver_process_test
  SOURCES driver_process_test.cpp
  LIBS swarm::driver swarm::runtime swarm::scenario swarm::launch
  LABELS integration
  TIMEOUT 90)
add_dependencies(driver_process_test swarm-driver swarm)
