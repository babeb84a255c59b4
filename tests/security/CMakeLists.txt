# swarm::security: certificates, S/MIME signatures, documents and the keystore (no DDS).
swarm_add_gtest(security_test
  SOURCES pki_test.cpp keystore_test.cpp check_test.cpp
  LIBS swarm::security
  LABELS quick
  TIMEOUT 60)
