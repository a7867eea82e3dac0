# `granum calibrate` (docs/calibration.md)
# calibration file errors, curves (mean, band, monotone, NaN), features and the objective on
# constructed curves with known answers, the journal's replay
granum_test(calibrate_unit unit calibrate_unit_test.cpp)
target_link_libraries(calibrate_unit PRIVATE granum::calibrate)
target_compile_definitions(calibrate_unit PRIVATE GRANUM_CALIBRATE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# end to end on the Hertz sphere: recovery of a hidden E (verify), SIGKILL + --resume against a
# straight run, failed evaluations and bad inputs (tests/calibrate/calibrate_test.sh)
foreach(mode recovery resume failed)
  add_test(NAME calibrate_${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases
                   ${CMAKE_CURRENT_BINARY_DIR}/${mode}_work ${mode})
endforeach()
set_tests_properties(calibrate_recovery PROPERTIES LABELS verify ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 180)
set_tests_properties(calibrate_resume calibrate_failed PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 180)

# docs/calibration.md carries the calibration file's key tables as `granum keys calibration` prints them
add_test(NAME calibrate_docs_keys
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/program/docs_keys_test.sh $<TARGET_FILE:granum>
                 ${PROJECT_SOURCE_DIR}/docs/calibration.md calibration)
set_tests_properties(calibrate_docs_keys PROPERTIES LABELS unit)

# recovery on a 300-primary bonded granule built once by `prepare` (about 4 min on 2 cores)
add_test(NAME calibrate_granule
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_granule_test.sh $<TARGET_FILE:granum>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cases ${CMAKE_CURRENT_BINARY_DIR}/granule_work)
set_tests_properties(calibrate_granule PROPERTIES LABELS validate ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 900)
