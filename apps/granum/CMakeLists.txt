add_executable(granum main.cpp)
target_link_libraries(granum PRIVATE granum::app CLI11::CLI11)
