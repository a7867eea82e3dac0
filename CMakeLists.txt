cmake_minimum_required(VERSION 3.25)
project(granum VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRANUM_WERROR "Treat warnings as errors" OFF)
option(GRANUM_BUILD_TESTS "Build the tests" ON)
option(GRANUM_BUILD_BENCH "Build the benchmarks" ON)
option(GRANUM_FUZZ "Also build the libFuzzer targets (clang; preset fuzz, make fuzz)" OFF)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# Highway (Debian's libhwy-dev): the vectorised pair kernel, dispatched at run time.
find_package(hwy CONFIG REQUIRED)
# The Python module granum._core (python/, docs/python.md): on when pybind11 (Debian's pybind11-dev)
# and the headers of /usr/bin/python3 are found; the C++ build does not need them.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(granum_python_default ON)
else()
  set(granum_python_default OFF)
endif()
option(GRANUM_PYTHON "Build the Python module granum._core (needs pybind11-dev)" ${granum_python_default})

# OpenMPI (Debian's libopenmpi-dev): the MPI transport of the communication object
# (src/granum/parallel, docs/parallel.md). Without it granum builds and runs on one rank.
find_package(MPI QUIET COMPONENTS CXX)
option(GRANUM_MPI "Build the MPI transport (needs libopenmpi-dev)" ${MPI_CXX_FOUND})

# Reproducible floating point (ARCHITECTURE.md): no contraction into FMA, never -ffast-math.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
if(GRANUM_WERROR)
  add_compile_options(-Werror)
endif()

add_library(granum_core
  src/granum/core/team.cpp
  src/granum/state/particle_store.cpp
  src/granum/state/material.cpp
  src/granum/contact/contact_law.cpp
  src/granum/contact/damping/tsuji.cpp
  src/granum/neighbor/neighbor_list.cpp
  src/granum/sim/simulation.cpp
  src/granum/sim/contact_forces.cpp
  src/granum/sim/pair_kernel_simd.cpp
  src/granum/sim/drift_kernel_simd.cpp
  src/granum/sim/bond_forces.cpp
  src/granum/sim/critical_step.cpp
  src/granum/sim/decomposition.cpp
  src/granum/sim/replica.cpp
  src/granum/generate/size_distribution.cpp
  src/granum/generate/insertion.cpp
  src/granum/generate/pour.cpp
  src/granum/generate/granule.cpp
  src/granum/measure/wall_load.cpp
  src/granum/measure/oedometer.cpp
  src/granum/measure/oedometer_analysis.cpp
  src/granum/measure/tracking.cpp
  src/granum/measure/crush_analysis.cpp
  src/granum/measure/contact_energy.cpp
  src/granum/protocol/pressure_servo.cpp
  src/granum/parallel/comm.cpp
  src/granum/parallel/local_comm.cpp
  src/granum/parallel/slabs.cpp
  src/granum/parallel/halo.cpp
  src/granum/parallel/reduce.cpp
)
add_library(granum::core ALIAS granum_core)
target_include_directories(granum_core PUBLIC src)
target_link_libraries(granum_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt PRIVATE hwy::hwy)
target_compile_definitions(granum_core PUBLIC GRANUM_VERSION="${PROJECT_VERSION}")

if(GRANUM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(granum_mpi src/granum/parallel/mpi_comm.cpp)
  target_link_libraries(granum_mpi PUBLIC granum_core MPI::MPI_CXX)
endif()

# I/O around the engine: ParaView output, checkpoints, particle import/export (src/granum/io).
add_subdirectory(src/granum/io)
# The program: case files, stages, runner, outputs, command line (src/granum/app, apps/granum).
add_subdirectory(src/granum/app)
# `granum calibrate`: fitting case values to a measured curve (src/granum/calibrate)
add_subdirectory(src/granum/calibrate)
add_subdirectory(apps/granum)
if(GRANUM_PYTHON)
  # the libraries go into a shared module too; the program links the same objects, so a run from
  # Python and from the command line execute the same code
  set_target_properties(granum_core granum_io granum_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

if(GRANUM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(GRANUM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
