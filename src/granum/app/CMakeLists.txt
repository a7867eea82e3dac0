# The program's library: case files, stages, runner, outputs (owned by the program work).
add_library(granum_app
  placeholder.cpp
)
add_library(granum::app ALIAS granum_app)
target_link_libraries(granum_app PUBLIC granum::io tomlplusplus::tomlplusplus fmt::fmt)
