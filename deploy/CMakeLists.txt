# Deployments across hosts (`swarm deploy`: the deployment file and the per-host files it
# emits) and the Cyclone DDS configuration files (cyclonedds-loopback.xml).

add_library(swarm_deploy src/deployment.cpp src/emit.cpp)
add_library(swarm::deploy ALIAS swarm_deploy)
target_include_directories(swarm_deploy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_deploy PUBLIC swarm::config swarm::core PRIVATE swarm::scenario)

# `swarm deploy --secure`: a deployment's DDS Security identities and per-host key directories
# (apart from swarm_deploy, which stays text only, without OpenSSL or DDS).
add_library(swarm_deploy_keys src/keys.cpp)
add_library(swarm::deploy_keys ALIAS swarm_deploy_keys)
target_link_libraries(swarm_deploy_keys PUBLIC swarm::deploy swarm::runtime swarm::security)
