# `granum calibrate` (docs/calibration.md)
# calibration file errors, curves (mean, band, monotone, NaN), features and the objective on
# constructed curves with known answers, the journal's replay
granum_test(calibrate_unit unit calibrate_unit_test.cpp)
target_link_libraries(calibrate_unit PRIVATE granum::calibrate)
target_compile_definitions(calibrate_unit PRIVATE GRANUM_CALIBRATE_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
