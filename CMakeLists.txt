cmake_minimum_required(VERSION 3.22)
project(swarm_runtime VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

option(SWARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SWARM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# scripts/fuzz.sh sets it, with clang-14 and the sanitizer flags: fuzz/ then builds libFuzzer
# programs instead of the corpus replay tests.
option(SWARM_FUZZ "Build the fuzz harnesses as libFuzzer programs (clang)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Every executable lands in build/bin so tests and scripts find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_subdirectory(core)
add_subdirectory(scenario)
add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(cli)
add_subdirectory(idl)
add_subdirectory(dds)
add_subdirectory(security)
add_subdirectory(runtime)
add_subdirectory(launch)
add_subdirectory(deploy)
add_subdirectory(runlog)
add_subdirectory(simworld)
add_subdirectory(coordinator)
add_subdirectory(agent)
add_subdirectory(recorder)
add_subdirectory(mocap)
add_subdirectory(driver)
add_subdirectory(view)

# `cmake --install build [--prefix P]`: the programs into P/bin (deployments' bin_dir); they
# find each other there as they do in build/bin.
install(TARGETS swarm swarm-simworld swarm-coordinator swarm-agent swarm-recorder swarm-mocap
                swarm-driver swarm-view
        RUNTIME DESTINATION bin)

if(SWARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWARM_BUILD_TESTS OR SWARM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(SWARM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
