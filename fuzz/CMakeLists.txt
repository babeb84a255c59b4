# Fuzz harnesses, one per input surface: fuzz/<name>.cpp defines LLVMFuzzerTestOneInput, its seed
# corpus is fuzz/corpus/<name>/ (small files; fuzz/seeds.py writes the binary ones).
#  - SWARM_FUZZ=ON (scripts/fuzz.sh: clang-14, the whole tree compiled with
#    -fsanitize=fuzzer-no-link,address,undefined): fuzz_<name> is a libFuzzer program.
#  - otherwise fuzz_<name> replays its corpus once (replay_main.cpp), as the quick test
#    fuzz_<name>_replay: every seed, and every input that ever broke a harness (added to the
#    corpus with its fix), stays passing in the normal build and under scripts/sanitize.sh.
#    And, when clang-14 is installed (scripts/setup.sh), the label `fuzz` fuzzes: fuzz_build
#    builds build-fuzz/ with scripts/fuzz.sh, then fuzz_<name>_run fuzzes one harness for
#    SWARM_FUZZ_SECONDS. They run alone (RUN_SERIAL), so their load cannot disturb the timed
#    tests.
if(NOT SWARM_FUZZ)
  set(SWARM_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz_<name>_run test fuzzes")
  find_program(SWARM_CLANGXX_14 clang++-14)
  if(SWARM_CLANGXX_14)
    add_test(NAME fuzz_build COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build-only)
    set_tests_properties(fuzz_build PROPERTIES LABELS fuzz TIMEOUT 3600 RUN_SERIAL TRUE
                                               FIXTURES_SETUP swarm_fuzz_build)
  endif()
endif()

function(swarm_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  if(SWARM_FUZZ)
    add_executable(fuzz_${name} ${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} ${name}.cpp replay_main.cpp)
    add_test(NAME fuzz_${name}_replay
             COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_${name}_replay PROPERTIES LABELS quick TIMEOUT 120)
    if(SWARM_CLANGXX_14)
      add_test(NAME fuzz_${name}_run
               COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${SWARM_FUZZ_SECONDS} ${name})
      math(EXPR timeout "${SWARM_FUZZ_SECONDS} + 300")
      set_tests_properties(fuzz_${name}_run PROPERTIES LABELS fuzz TIMEOUT ${timeout}
                                                       RUN_SERIAL TRUE
                                                       FIXTURES_REQUIRED swarm_fuzz_build)
    endif()
  endif()
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  # support/emitted_words.hpp is shared with tests/deploy.
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                  ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(fuzz_${name} PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

swarm_add_fuzzer(vrpn_stream LIBS swarm::mocap)
swarm_add_fuzzer(create_oi LIBS swarm::driver)
swarm_add_fuzzer(wire_pose_frame LIBS swarm::runtime swarm::idl)
swarm_add_fuzzer(wire_connectivity LIBS swarm::runtime swarm::idl)
swarm_add_fuzzer(wire_command LIBS swarm::runtime swarm::idl)
swarm_add_fuzzer(driver_config LIBS swarm::driver)
swarm_add_fuzzer(mocap_config LIBS swarm::mocap)
swarm_add_fuzzer(deploy_config LIBS swarm::deploy swarm::scenario)
swarm_add_fuzzer(deploy_emit LIBS swarm::deploy swarm::scenario)
swarm_add_fuzzer(scenario_load LIBS swarm::scenario swarm::core)
