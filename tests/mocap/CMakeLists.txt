# swarm-mocap: VRPN wire format, config, frame mapping and staleness in-process; the real
# binary against a scripted VRPN server (test_vrpn_server.hpp) over loopback. DDS domains 190-199
# (replay: 195-197), 200-201 for whole runs, 202-205 for the ROS 2 source.
swarm_add_gtest(mocap_unit_test
  SOURCES mocap_unit_test.cpp
  LIBS swarm::mocap
  LABELS quick)
swarm_add_gtest(mocap_process_test
  SOURCES mocap_process_test.cpp
  LIBS swarm::mocap swarm::runtime swarm::launch
  LABELS quick
  TIMEOUT 90)
add_dependencies(mocap_process_test swarm-mocap)

# The ROS 2 pose source (PoseStamped, RigidBodies, NamedPoseArray from tracking nodes):
# in-process against the BodyTable and the XCDR1 bytes (domains 202, 206-208), and the real
# binary with ROS 2-only, array and mixed VRPN + ROS 2 configs (203-205, 209, 219).
swarm_add_gtest(mocap_ros2_source_test
  SOURCES ros2_source_test.cpp
  LIBS swarm::mocap
  LABELS quick)
swarm_add_gtest(mocap_ros2_process_test
  SOURCES ros2_process_test.cpp
  LIBS swarm::mocap swarm::runtime swarm::launch
  LABELS quick
  TIMEOUT 90)
add_dependencies(mocap_ros2_process_test swarm-mocap)

# The replay source: log reader and playback schedule in-process (quick); swarm-mocap --replay
# and the live bridge's end of run against DDS readers (quick, domains 195-197).
swarm_add_gtest(mocap_replay_unit_test
  SOURCES replay_unit_test.cpp
  LIBS swarm::mocap
  LABELS quick)
swarm_add_gtest(mocap_replay_process_test
  SOURCES replay_process_test.cpp
  LIBS swarm::mocap swarm::runtime swarm::launch
  LABELS quick
  TIMEOUT 90)
add_dependencies(mocap_replay_process_test swarm swarm-mocap)

# Whole runs with swarm-mocap as the world: `swarm run --world replay` against the original
# run's commands, `swarm run --world mocap` on the scripted VRPN server. Domains 200-201.
swarm_add_gtest(mocap_system_test
  SOURCES mocap_system_test.cpp
  LIBS swarm::mocap swarm::runtime swarm::launch swarm::scenario swarm::core
  LABELS integration
  TIMEOUT 150)
add_dependencies(mocap_system_test swarm swarm-mocap swarm-coordinator swarm-agent swarm-recorder)

# Replaying a run.mcap: its rows are log.csv's, damaged files are exit 2, and `swarm run --world
# replay --replay run.mcap` (domain 182).
swarm_add_gtest(mocap_replay_mcap_test
  SOURCES replay_mcap_test.cpp
  LIBS swarm::mocap swarm::runlog_run swarm::sim swarm::scenario swarm::launch
  LABELS integration
  TIMEOUT 120)
add_dependencies(mocap_replay_mcap_test swarm swarm-mocap swarm-coordinator swarm-agent swarm-recorder)

# The bridge's socket layer in-process: the move-only fd type, partial and failed sends, and a
# VrpnConnection against the scripted server on loopback (no DDS).
find_package(spdlog REQUIRED)
swarm_add_gtest(mocap_vrpn_connection_test
  SOURCES vrpn_connection_test.cpp
  LIBS swarm::mocap spdlog::spdlog
  LABELS quick)

# The bridge against the real vrpn_server (scripts/vrpn-real-check.sh builds it from the tree
# SWARM_VRPN_SOURCE names; DDS domain 228, its own discovery tag); skipped (77) without it, as
# always in CI, which cannot download vrpn.
add_test(NAME mocap_vrpn_real_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vrpn_real_check_test.sh)
set_tests_properties(mocap_vrpn_real_check PROPERTIES
  SKIP_RETURN_CODE 77 LABELS integration TIMEOUT 900
  ENVIRONMENT "SWARM_BIN_DIR=$<TARGET_FILE_DIR:swarm-mocap>")
