swarm_add_gtest(config_reader_test
  SOURCES yaml_reader_test.cpp robot_ids_test.cpp
  LIBS swarm::config
  LABELS quick)
