add_library(granum_io
  atomic_file.cpp
  vtk_writer.cpp
  checkpoint.cpp
  particle_io.cpp
  granule_file.cpp
)
add_library(granum::io ALIAS granum_io)
target_link_libraries(granum_io PUBLIC granum::core fmt::fmt)
