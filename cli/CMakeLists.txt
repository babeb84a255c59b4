# `swarm`: the user-facing entry point (subcommands sim, run, report, deploy, view, scenario, estop).
find_package(CLI11 REQUIRED)
add_executable(swarm
  src/main.cpp
  src/progress.cpp
  src/sim_command.cpp
  src/run_command.cpp
  src/report_command.cpp
  src/deploy_command.cpp
  src/interrupt.cpp
  src/view_command.cpp
  src/scenario_command.cpp
  src/estop_command.cpp
  src/set_command.cpp
  src/process_tag.cpp
  src/keys_command.cpp
)
target_link_libraries(swarm PRIVATE swarm::runtime swarm::sim swarm::scenario swarm::launch swarm::deploy swarm::deploy_keys swarm::driver swarm::mocap swarm::runlog_run
                      CLI11::CLI11)
# `swarm report` finds report/plot.py and scenarios/ in the source tree.
target_compile_definitions(swarm PRIVATE SWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
