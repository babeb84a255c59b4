# swarm deploy: deployment files, emitted per-host files (secured: per-host key directories),
# launch scripts on loopback (DDS domains 221-222). The multi-host tests in network namespaces
# are netns_test.cpp.
swarm_add_gtest(deploy_test
  SOURCES deployment_test.cpp secure_deploy_test.cpp
  LIBS swarm::deploy swarm::dds swarm::launch swarm::security
  LABELS quick
  TIMEOUT 120)
add_dependencies(deploy_test swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder)

# Multi-host runs in network namespaces the tests make and remove (root; skipped otherwise).
find_package(nlohmann_json 3 REQUIRED)
swarm_add_gtest(multihost_test
  SOURCES netns_test.cpp
  LIBS swarm::launch swarm::driver nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 240)
add_dependencies(multihost_test swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder
                 swarm-driver)
