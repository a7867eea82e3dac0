# The program's library: case files, stages, runner, outputs (owned by the program work).
add_library(granum_app
  toml_reader.cpp
  key_table.cpp
  bond_section.cpp
  case_keys.cpp
  case_parser.cpp
  section_readers.cpp
  wall_reader.cpp
  particles_reader.cpp
  stage_reader.cpp
  wall_keys.cpp
  particles_keys.cpp
  stage_keys.cpp
  model_keys.cpp
  particle_insertion.cpp
  case_builder.cpp
  unit_sanity.cpp
  preflight.cpp
  pair_table.cpp
  check_command.cpp
  csv_log.cpp
  progress.cpp
  runner_state.cpp
  run_report.cpp
  blowup_report.cpp
  initial_overlaps.cpp
  restart.cpp
  restart_guard.cpp
  runner.cpp
  runner_grains.cpp
  runner_lab.cpp
  runner_ranks.cpp
  continuation.cpp
  commands.cpp
  # the lab tests (src/granum/protocol/): each a module the runner does not name
  ../protocol/registry.cpp
  ../protocol/oedometer/oedometer_parse.cpp
  ../protocol/oedometer/oedometer_lab.cpp
  ../protocol/oedometer/oedometer_report.cpp
  ../protocol/crush/crush_parse.cpp
  ../protocol/crush/crush_lab.cpp
  ../protocol/crush/crush_report.cpp
  ../protocol/crush/bond_view.cpp
)
add_library(granum::app ALIAS granum_app)
target_link_libraries(granum_app PUBLIC granum::io tomlplusplus::tomlplusplus fmt::fmt)
# `granum plot` falls back to the source tree's scripts/granum_plot.py
target_compile_definitions(granum_app PRIVATE GRANUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
