find_package(GTest REQUIRED)
include(GoogleTest)

# granum_test(NAME LABEL source...): one executable, registered as one ctest with the label.
function(granum_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE granum::core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  # Idle OpenMP threads sleep instead of spinning: on a loaded 2-core machine spinning threads made
  # small runs 5-10x slower. No effect on results.
  set_tests_properties(${name} PROPERTIES LABELS ${label} ENVIRONMENT "OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive")
endfunction()

granum_test(unit_core unit unit/core_test.cpp)
granum_test(unit_neighbor unit unit/neighbor_test.cpp)
granum_test(unit_contact_rows unit unit/contact_rows_test.cpp)
granum_test(unit_generate unit unit/generate_test.cpp)
granum_test(unit_blowup unit unit/blowup_test.cpp)
granum_test(unit_bond unit unit/bond_unit_test.cpp)
granum_test(unit_sphere_wall unit unit/sphere_wall_test.cpp)
granum_test(unit_granule unit unit/granule_test.cpp)
granum_test(unit_crush_analysis unit unit/crush_analysis_test.cpp)
granum_test(unit_phase_times unit unit/phase_times_test.cpp)
granum_test(unit_team unit unit/team_test.cpp)
granum_test(unit_pair_kernel_simd unit unit/pair_kernel_simd_test.cpp)
target_link_libraries(unit_pair_kernel_simd PRIVATE hwy::hwy)
granum_test(unit_drift_kernel_simd unit unit/drift_kernel_simd_test.cpp)
target_link_libraries(unit_drift_kernel_simd PRIVATE hwy::hwy)
granum_test(unit_parallel unit parallel/parallel_test.cpp)
# A decomposed Simulation on 1 to 4 in-process ranks against the serial run, bit for bit.
granum_test(verify_decomposed_simulation verify parallel/simulation_ranks_test.cpp)
# The same scenarios on MPI ranks (label mpi), when built with MPI; else one test that says so.
if(GRANUM_MPI)
  add_executable(mpi_parallel parallel/mpi_parallel_test.cpp)
  target_link_libraries(mpi_parallel PRIVATE granum_mpi)
  target_include_directories(mpi_parallel PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  foreach(np 1 2 3 4)
    add_test(NAME mpi_parallel_${np} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                                             $<TARGET_FILE:mpi_parallel>)
    # OpenMPI refuses root unless told; CI runs as root in a throw-away machine.
    set_tests_properties(mpi_parallel_${np} PROPERTIES LABELS mpi TIMEOUT 300 ENVIRONMENT
      "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
  # A decomposed Simulation over MPI ranks against the serial run, bit for bit.
  add_executable(mpi_decomposed_simulation parallel/mpi_simulation_test.cpp)
  target_link_libraries(mpi_decomposed_simulation PRIVATE granum_mpi)
  target_include_directories(mpi_decomposed_simulation PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  foreach(np 1 2 3 4)
    add_test(NAME mpi_decomposed_simulation_${np} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np}
                                                          --oversubscribe $<TARGET_FILE:mpi_decomposed_simulation>)
    set_tests_properties(mpi_decomposed_simulation_${np} PROPERTIES LABELS mpi TIMEOUT 300 ENVIRONMENT
      "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
  # `granum run` and `restart` under mpirun: the serial run's bytes on 2 to 4 ranks and 2 x 2 threads,
  # kill -9 and a restart on another rank count, a killed rank (tests/parallel/mpi_run_test.sh)
  add_test(NAME mpi_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parallel/mpi_run_test.sh $<TARGET_FILE:granum>
                                ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi_run PROPERTIES LABELS mpi TIMEOUT 900 ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  # The lab tests on several ranks: Sample 1 and the small granule to breakage give the serial bytes
  # on 2, 3, 4 ranks and 2 x 2 threads, shortened in make test, as shipped under validate
  # (tests/parallel/mpi_lab_test.sh)
  foreach(mode quick full)
    set(name mpi_lab)
    set(label mpi)
    set(limit 900)
    if(mode STREQUAL "full")
      set(name mpi_lab_full)
      set(label "mpi;validate")
      set(limit 7200)
    endif()
    add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parallel/mpi_lab_test.sh $<TARGET_FILE:granum>
                                  ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples ${mode})
    set_tests_properties(${name} PROPERTIES LABELS "${label}" TIMEOUT ${limit} ENVIRONMENT
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
  # `granum check` under mpirun: one report (rank 0's), and the check's exit status
  add_test(NAME mpi_check COMMAND sh -c
    "d=$(mktemp -d); ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:granum> check ${PROJECT_SOURCE_DIR}/examples/oedometer/sample1.toml > $d/out 2>&1; rc=$?; n=$(grep -c '^ok' $d/out); rm -rf $d; echo \"exit $rc, $n reports\"; test $rc -eq 0 && test $n -eq 1")
  set_tests_properties(mpi_check PROPERTIES LABELS mpi TIMEOUT 120 ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
else()
  add_test(NAME mpi_parallel COMMAND ${CMAKE_COMMAND} -E echo
           "mpi_parallel skipped: granum was built without MPI (install libopenmpi-dev, reconfigure)")
  set_tests_properties(mpi_parallel PROPERTIES LABELS mpi)
endif()


add_subdirectory(verify)
add_subdirectory(io)
add_subdirectory(program)
add_subdirectory(calibrate)
add_subdirectory(oedometer)
add_subdirectory(validate)
add_subdirectory(fuzz)
if(GRANUM_PYTHON)
  add_subdirectory(python)
endif()
