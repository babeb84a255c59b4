find_package(GTest REQUIRED)
include(GoogleTest)

# DDS isolation: every test runs with its own Cyclone discovery tag (participants with
# different tags never meet), made of its executable's name and this build directory, and in
# GoogleTest executables the TEST's name too (support/dds_isolation.cpp). So tests that share a
# domain id, and two builds testing side by side on one host, never see each other's
# participants. Loopback only. Test domain ids go up to 232: with Cyclone's default DomainGain
# (250) the discovery ports of domains from 102 on (7400 + 250 d) fall inside Linux's ephemeral
# range (32768-60999), where any socket of the host may already hold one ("failed to bind to
# ANY:41150: address in use", seen once); a gain of 100 keeps every domain's ports under 30 700.
string(SHA1 _swarm_build_hash "${CMAKE_BINARY_DIR}")
string(SUBSTRING "${_swarm_build_hash}" 0 8 _swarm_build_hash)
function(swarm_test_dds_env out name)
  set(${out}
      "CYCLONEDDS_URI=<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces><AllowMulticast>spdp</AllowMulticast></General><Discovery><Tag>${name}-${_swarm_build_hash}</Tag><Ports><DomainGain>100</DomainGain></Ports></Discovery></Domain></CycloneDDS>"
      PARENT_SCOPE)
endfunction()

# Each TEST's own discovery tag (support/dds_isolation.cpp), compiled once and linked into every
# GoogleTest executable (an object library: its objects are linked whole, so the listener's
# static registration is never dropped as an unused archive member would be).
add_library(swarm_test_dds_isolation OBJECT support/dds_isolation.cpp)
target_link_libraries(swarm_test_dds_isolation PRIVATE GTest::gtest)

# swarm_add_gtest(NAME SOURCES a.cpp ... LIBS lib ... [LABELS quick|slow ...] [TIMEOUT s])
# One GoogleTest executable; each TEST becomes its own ctest entry so `ctest -j` spreads them.
function(swarm_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS quick)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} swarm_test_dds_isolation GTest::gtest
                                        GTest::gtest_main)
  # Shared helpers: #include "support/child.hpp" (running programs alongside the test; link
  # swarm::launch) and "support/process.hpp" (run a command to completion).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE
    SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWARM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  swarm_test_dds_env(dds_env ${name})
  gtest_discover_tests(${name}
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT "${dds_env}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# swarm_add_js_test(NAME FILE tests/js/... [BROWSER] [TIMEOUT s] [LABELS ...])
# A JavaScript test run by node with the reference clients of tests/js (npm ci by
# scripts/setup.sh). Skipped (exit 77) only when node, or with BROWSER Chromium, is absent.
function(swarm_add_js_test name)
  cmake_parse_arguments(ARG "BROWSER" "FILE;TIMEOUT" "LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS integration)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 180)
  endif()
  set(browser_flag "")
  if(ARG_BROWSER)
    set(browser_flag --browser)
  endif()
  add_test(NAME ${name}
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/js/run-test.sh ${browser_flag}
                   ${PROJECT_SOURCE_DIR}/${ARG_FILE})
  swarm_test_dds_env(dds_env ${name})
  set_tests_properties(${name} PROPERTIES
    LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT} SKIP_RETURN_CODE 77
    ENVIRONMENT "SWARM_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};SWARM_SOURCE_DIR=${PROJECT_SOURCE_DIR};${dds_env}")
endfunction()

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(scenario)
add_subdirectory(sim)
add_subdirectory(cli)
add_subdirectory(dds)
add_subdirectory(security)
add_subdirectory(report)
add_subdirectory(agent)
add_subdirectory(recorder)
add_subdirectory(runlog)
add_subdirectory(simworld)
add_subdirectory(coordinator)
add_subdirectory(runtime)
add_subdirectory(deploy)
add_subdirectory(mocap)
add_subdirectory(driver)
add_subdirectory(view)
add_subdirectory(bench)
add_subdirectory(integration)
