# io tests (ParaView read-back, checkpoints, import)
granum_test(io_checkpoint unit checkpoint_test.cpp)
target_link_libraries(io_checkpoint PRIVATE granum::io)
granum_test(io_bond_checkpoint unit bond_checkpoint_test.cpp)
target_link_libraries(io_bond_checkpoint PRIVATE granum::io)
granum_test(io_particles unit particle_io_test.cpp)
target_link_libraries(io_particles PRIVATE granum::io)

# ParaView read-back: a C++ program writes frames and reference CSVs, then VTK's own readers
# (Debian's python3-vtk9, only under /usr/bin/python3) read them back.
add_executable(io_vtk_frames vtk_frames.cpp)
target_link_libraries(io_vtk_frames PRIVATE granum::io)
target_include_directories(io_vtk_frames PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME io_vtk_write COMMAND io_vtk_frames ${CMAKE_CURRENT_BINARY_DIR}/vtk_frames)
add_test(NAME io_vtk_read COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/read_vtk.py
         ${CMAKE_CURRENT_BINARY_DIR}/vtk_frames)
set_tests_properties(io_vtk_write PROPERTIES LABELS unit FIXTURES_SETUP io_vtk_frames ENVIRONMENT "OMP_NUM_THREADS=2")
set_tests_properties(io_vtk_read PROPERTIES LABELS unit FIXTURES_REQUIRED io_vtk_frames)
granum_test(io_vtk unit vtk_writer_test.cpp)
target_link_libraries(io_vtk PRIVATE granum::io)

# `granum plot`: scripts/granum_plot.py on synthetic run folders.
add_test(NAME io_plot COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py
         ${PROJECT_SOURCE_DIR}/scripts/granum_plot.py)
set_tests_properties(io_plot PROPERTIES LABELS unit)
# `granum plot`'s oedometer figures (scripts/plots/oedometer.py) on a constructed e-log sigma'_v curve.
add_test(NAME io_plot_oedometer COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/oedometer_plot_test.py
         ${PROJECT_SOURCE_DIR}/scripts/granum_plot.py)
set_tests_properties(io_plot_oedometer PROPERTIES LABELS unit)
granum_test(io_granule_file unit granule_file_test.cpp)
target_link_libraries(io_granule_file PRIVATE granum::io)
# `granum plot`'s crushing-test figures (scripts/plots/crush.py) on a constructed F(s) curve.
add_test(NAME io_plot_crush COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/crush_plot_test.py
         ${PROJECT_SOURCE_DIR}/scripts/granum_plot.py)
set_tests_properties(io_plot_crush PROPERTIES LABELS unit)
