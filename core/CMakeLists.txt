# The controller library: the paper's equations as free functions over Eigen types.
# No DDS, no logging, no I/O: shared by the processes, the in-process runner and the tests.
add_library(swarm_core
  src/bump.cpp
  src/graph.cpp
  src/sparse_graph.cpp
  src/lanczos.cpp
  src/neighbour_grid.cpp
  src/potentials.cpp
  src/controller.cpp
  src/kinematics.cpp
  src/scenario.cpp
  src/schedule.cpp
  src/step_scale.cpp
)
add_library(swarm::core ALIAS swarm_core)
target_include_directories(swarm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_core PUBLIC Eigen3::Eigen)
