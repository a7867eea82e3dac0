# granum._core, the pybind11 module behind the Python package python/granum (docs/python.md).
# The build's python/ folder holds the whole package: PYTHONPATH=build/release/python.
pybind11_add_module(granum_python MODULE NO_EXTRAS src/module.cpp src/case.cpp src/simulation.cpp)
set_target_properties(granum_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/granum
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(granum_python PRIVATE granum::app)

# the pure-Python part, copied next to the module when it changes
file(GLOB granum_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/granum/*)
set(granum_py_outputs)
foreach(src IN LISTS granum_py_sources)
  get_filename_component(name ${src} NAME)
  if(name STREQUAL "__pycache__")
    continue()
  endif()
  set(dst ${PROJECT_BINARY_DIR}/python/granum/${name})
  add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${dst} DEPENDS ${src})
  list(APPEND granum_py_outputs ${dst})
endforeach()
add_custom_target(granum_python_files ALL DEPENDS ${granum_py_outputs})
add_dependencies(granum_python granum_python_files)
