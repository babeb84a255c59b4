# bench/rtps_census.py's RTPS parsing, on messages built here (the capture itself needs root and
# a live swarm: bench/participants_bench.sh CENSUS=SECONDS runs it).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME bench_rtps_census_test
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/rtps_census_test.py
                 ${PROJECT_SOURCE_DIR}/bench/rtps_census.py)
set_tests_properties(bench_rtps_census_test PROPERTIES LABELS quick TIMEOUT 60)
