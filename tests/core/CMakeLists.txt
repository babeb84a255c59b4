# Unit and property tests of the controller library (swarm::core), one executable per header.
# Shared seeded configurations and finite-difference helpers: random_config.hpp.
swarm_add_gtest(core_bump_test SOURCES bump_test.cpp LIBS swarm::core LABELS quick)
swarm_add_gtest(core_graph_test SOURCES graph_test.cpp LIBS swarm::core LABELS quick)
swarm_add_gtest(core_sparse_graph_test SOURCES sparse_graph_test.cpp LIBS swarm::core LABELS quick)
swarm_add_gtest(core_neighbour_grid_test SOURCES neighbour_grid_test.cpp LIBS swarm::core LABELS quick)
swarm_add_gtest(core_potentials_test SOURCES potentials_test.cpp LIBS swarm::core LABELS quick)
swarm_add_gtest(core_controller_test SOURCES controller_test.cpp LIBS swarm::core LABELS quick)
swarm_add_gtest(core_kinematics_test SOURCES kinematics_test.cpp LIBS swarm::core LABELS quick)
swarm_add_gtest(core_scenario_test SOURCES scenario_test.cpp LIBS swarm::core LABELS quick)
swarm_add_gtest(core_step_scale_test SOURCES step_scale_test.cpp LIBS swarm::core LABELS quick)
