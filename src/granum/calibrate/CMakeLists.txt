# `granum calibrate` (docs/calibration.md): calibration file, curves, objective, workers, journal,
# optimiser (NLopt, Debian's libnlopt-cxx-dev found through pkg-config), report.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT_CXX REQUIRED IMPORTED_TARGET nlopt_cxx)
add_library(granum_calibrate
  calibration_file.cpp
  measured_curve.cpp
  objective.cpp
  json_path.cpp
  journal.cpp
  workers.cpp
  optimiser.cpp
  report.cpp
  calibrate.cpp
)
add_library(granum::calibrate ALIAS granum_calibrate)
target_link_libraries(granum_calibrate PUBLIC granum::app PkgConfig::NLOPT_CXX)
target_compile_definitions(granum_calibrate PRIVATE GRANUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
