# Whole-system tests: `swarm run` starting every process, compared with the reference runner.
swarm_add_gtest(integration_lockstep_test
  SOURCES lockstep_test.cpp
  LIBS swarm::sim swarm::scenario
  LABELS integration
  TIMEOUT 300)
add_dependencies(integration_lockstep_test swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder)

# Common saturation and the guard (the saturation study's modes) in lockstep processes: log.csv
# byte for byte and summary.json's measures as `swarm sim`'s (DDS domains 168, 169, 174, 175);
# and in real time, 2 s each (183, 184).
find_package(nlohmann_json 3 REQUIRED)
swarm_add_gtest(integration_lockstep_step_test
  SOURCES lockstep_step_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300)
add_dependencies(integration_lockstep_step_test swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder)

# Faults injected into `swarm run`s (real time: a killed agent, SIGINT to the launcher, SIGTERM
# to the coordinator; lockstep: the recorder paused; swarm estop mid-run): short runs, DDS domains
# 171-173, 176 and 65.
# The test joins the run's domain (loopback) to inject each fault at a known tick.
swarm_add_gtest(integration_faults_test
  SOURCES faults_test.cpp
  LIBS swarm::sim swarm::scenario swarm::runtime swarm::launch nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 120)
add_dependencies(integration_faults_test swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder)

# Experiment 2 in real time (40 s of wall clock), DDS domain 170.
swarm_add_gtest(integration_realtime_test
  SOURCES realtime_test.cpp
  LIBS swarm::sim swarm::scenario swarm::runtime swarm::launch nlohmann_json::nlohmann_json
  LABELS slow
  TIMEOUT 240)
add_dependencies(integration_realtime_test swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder)

# swarm set against a lockstep run: new formations reached, bad updates refused, the record
# replays in swarm sim byte for byte. DDS domain 87.
swarm_add_gtest(integration_live_update_test
  SOURCES live_update_test.cpp
  LIBS swarm::scenario swarm::launch swarm::runlog_run nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300)

# A secured lockstep run (swarm run --keys) equals swarm sim while an unsecured participant gets
# nothing in or out; processes refuse bad keystores. DDS domain 86.
swarm_add_gtest(integration_secure_test
  SOURCES secure_test.cpp
  LIBS swarm::runtime swarm::launch nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300)

# swarm run --secure: a fresh keystore in the out directory, and a secured lockstep experiment 2
# (5 s) equals swarm sim. DDS domain 20.
swarm_add_gtest(integration_secure_run_test
  SOURCES secure_run_test.cpp
  LIBS swarm::launch
  LABELS integration
  TIMEOUT 300)
add_dependencies(integration_secure_run_test swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder)

# swarm-test-insider (test-only): a process with a permitted identity that lies in the payload
# of its commands (another robot's id), for the break-in tests.
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
add_executable(swarm-test-insider insider_main.cpp)
target_link_libraries(swarm-test-insider PRIVATE swarm::runtime spdlog::spdlog CLI11::CLI11)

# Break-in tests of a secured domain (issue 11, items 3-5): an insider lying in the payload, bad
# key material refused at start, replayed packets (in a network namespace: root, skipped
# otherwise). DDS domains 90-92.
swarm_add_gtest(integration_secure_attack_test
  SOURCES secure_attack_test.cpp
  LIBS swarm::runtime swarm::launch swarm::security swarm::scenario
  LABELS integration
  TIMEOUT 300)
add_dependencies(integration_secure_attack_test swarm swarm-simworld swarm-coordinator swarm-agent
                 swarm-recorder swarm-test-insider)
