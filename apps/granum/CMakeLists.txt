add_executable(granum main.cpp)
target_link_libraries(granum PRIVATE granum::app granum::calibrate CLI11::CLI11)
