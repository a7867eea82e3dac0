add_executable(granum main.cpp)
target_link_libraries(granum PRIVATE granum::app granum::calibrate CLI11::CLI11)
if(GRANUM_MPI)
  # `granum run` under mpirun (docs/parallel.md): the only place that includes mpi.h
  target_link_libraries(granum PRIVATE granum_mpi)
  target_compile_definitions(granum PRIVATE GRANUM_WITH_MPI=1)
endif()
