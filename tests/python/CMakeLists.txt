# The Python API (python/granum, docs/python.md) under /usr/bin/python3 and pytest: one ctest per
# file, each a few seconds. GRANUM_BIN is the program the Python runs are compared with.
function(granum_pytest name label file)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRANUM_BIN=$<TARGET_FILE:granum>;GRANUM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive;PYTHONDONTWRITEBYTECODE=1")
endfunction()

granum_pytest(python_module unit test_module.py)
granum_pytest(python_case unit test_case.py)
granum_pytest(python_simulation unit test_simulation.py)
granum_pytest(python_interrupt unit test_interrupt.py)
granum_pytest(python_sweep unit test_sweep.py)
granum_pytest(python_setters unit test_setters.py)
granum_pytest(python_stubs unit test_stubs.py)
granum_pytest(python_case_types unit test_case_types.py)
granum_pytest(python_example example test_example.py)
granum_pytest(python_notebook example test_notebook.py)
