# Google Benchmark programs. They link the same swarm::core the processes use and add no compile
# flags of their own, so the numbers are those of the library as shipped (CMake Release flags).
find_package(benchmark REQUIRED)

# swarm_bench_core: the controller library's per-tick work (coordinator and one agent) and the
# diagnostics the coordinator can publish (lambda2, the full pseudo-inverse). See docs/benchmarks.md.
add_executable(swarm_bench_core core_bench.cpp)
target_link_libraries(swarm_bench_core PRIVATE swarm::core benchmark::benchmark)
# The processes' malloc settings (a header of its own; the benchmark links core alone).
target_include_directories(swarm_bench_core PRIVATE ${PROJECT_SOURCE_DIR}/runtime/include)
# CHOLMOD (Debian libsuitesparse-dev) only for the factorization comparison beside Eigen's; core
# itself is Eigen only. Without it the comparison's CHOLMOD half is left out.
find_path(SWARM_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(SWARM_CHOLMOD_LIBRARY cholmod)
if(SWARM_CHOLMOD_INCLUDE_DIR AND SWARM_CHOLMOD_LIBRARY)
  target_include_directories(swarm_bench_core PRIVATE ${SWARM_CHOLMOD_INCLUDE_DIR})
  target_link_libraries(swarm_bench_core PRIVATE ${SWARM_CHOLMOD_LIBRARY})
  target_compile_definitions(swarm_bench_core PRIVATE SWARM_BENCH_CHOLMOD=1)
else()
  message(STATUS "CHOLMOD not found: swarm_bench_core compares Eigen's factorizations only")
  target_compile_definitions(swarm_bench_core PRIVATE SWARM_BENCH_CHOLMOD=0)
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _swarm_bench_config)
# Recorded in the benchmark's context block so a result file says how it was built.
target_compile_definitions(swarm_bench_core PRIVATE
  SWARM_BENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  SWARM_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  SWARM_BENCH_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_swarm_bench_config}}")

# swarm_bench_ddsping: a plain DDS round trip (ping/pong, two processes) with the runtime's DDS
# layer, QoS and loopback configuration; bench/runtime_bench.sh prints it beside the control-loop
# latency. Not a Google Benchmark program and not in ctest.
add_executable(swarm_bench_ddsping dds_pingpong.cpp)
target_link_libraries(swarm_bench_ddsping PRIVATE swarm::runtime swarm::dds swarm::idl)

# swarm_bench_mocap: tracker report -> PoseFrame at an agent-like reader, through the real
# swarm-mocap (child process) and a scripted VRPN server on 127.0.0.1 (the tests' one, included
# as is), beside swarm_bench_ddsping in the same run. Not a Google Benchmark program and not in
# ctest. Run it from the build's bin directory (or give --bin); see docs/benchmarks.md.
add_executable(swarm_bench_mocap mocap_bench.cpp)
target_include_directories(swarm_bench_mocap PRIVATE ${PROJECT_SOURCE_DIR}/tests/mocap)
target_link_libraries(swarm_bench_mocap PRIVATE swarm::mocap swarm::runtime swarm::dds swarm::idl)
add_dependencies(swarm_bench_mocap swarm-mocap swarm_bench_ddsping)

# swarm_bench_estop: swarm/estop -> Drive Direct 0 0 on a fake Create's serial line and -> zero
# Twist at a ROS 2 reader, through two real swarm-driver processes (100 trials by default), on
# loopback and/or across network-namespace hosts (--mode; the multi-host tests' NetnsLab and the
# DDS configuration `swarm deploy` emits). See docs/benchmarks.md, "Emergency stop".
add_executable(swarm_bench_estop estop_latency.cpp)
target_include_directories(swarm_bench_estop PRIVATE ${PROJECT_SOURCE_DIR}/tests
                                                     ${PROJECT_SOURCE_DIR}/tests/driver)
target_compile_definitions(swarm_bench_estop PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
target_link_libraries(swarm_bench_estop PRIVATE swarm::driver swarm::runtime swarm::scenario
                                                swarm::deploy swarm::launch swarm::dds swarm::idl)
add_dependencies(swarm_bench_estop swarm-driver)
if(SWARM_BUILD_TESTS)
  # The netns mode end to end (a few trials; passes when every stop reached both robots, no
  # time asserted). Skipped (77) only when network namespaces cannot be made (not root).
  add_test(NAME estop_netns_test COMMAND swarm_bench_estop --mode netns --trials 5 --domain 226)
  set_tests_properties(estop_netns_test PROPERTIES LABELS integration TIMEOUT 120
                                                   SKIP_RETURN_CODE 77)
endif()
