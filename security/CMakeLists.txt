# swarm::security: DDS Security material with OpenSSL (libcrypto) — certificate authorities,
# identity certificates, S/MIME-signed governance and permissions documents, and their checks
# before a participant is created. Generic: the swarm's roles and topics are in runtime/.
find_package(OpenSSL 3 REQUIRED)
add_library(swarm_security src/pki.cpp src/documents.cpp src/files.cpp src/check.cpp)
add_library(swarm::security ALIAS swarm_security)
target_include_directories(swarm_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_security PRIVATE OpenSSL::Crypto)
target_compile_features(swarm_security PUBLIC cxx_std_20)
# Debian installs the Cyclone DDS Security plugins in a private directory.
find_path(SWARM_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
  NO_DEFAULT_PATH REQUIRED)
target_compile_definitions(swarm_security PRIVATE
  SWARM_DDS_SECURITY_PLUGIN_DIR="${SWARM_DDS_SECURITY_PLUGIN_DIR}")
