# program tests (case files, bad-input corpus, stages, CLI)
granum_test(program_case_parser unit case_parser_test.cpp)
target_link_libraries(program_case_parser PRIVATE granum::app)
target_compile_definitions(program_case_parser PRIVATE GRANUM_PROGRAM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

granum_test(program_bond_section unit bond_section_test.cpp)
target_link_libraries(program_bond_section PRIVATE granum::app)
target_compile_definitions(program_bond_section PRIVATE GRANUM_PROGRAM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# [[particles]] granule = { ... } and [[wall]] type = "sphere": build, run, porosity, save and load
granum_test(program_granule_case unit granule_case_test.cpp)
target_link_libraries(program_granule_case PRIVATE granum::app)

granum_test(program_runner unit runner_test.cpp)
target_link_libraries(program_runner PRIVATE granum::app)
target_compile_definitions(program_runner PRIVATE GRANUM_PROGRAM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

granum_test(program_oedometer unit oedometer_test.cpp)
target_link_libraries(program_oedometer PRIVATE granum::app)
target_compile_definitions(program_oedometer PRIVATE GRANUM_PROGRAM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# `granum check` on every malformed case in bad/: exit status 2 and the expected message
add_test(NAME program_bad_inputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_corpus.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/bad)
set_tests_properties(program_bad_inputs PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2")

# the vector kernels against the scalar loops through the program, and no fused multiply-add
add_test(NAME program_simd_bitwise
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simd_bitwise_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases
                 ${CMAKE_CURRENT_BINARY_DIR}/simd_bitwise_work)
set_tests_properties(program_simd_bitwise PROPERTIES LABELS unit ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 600)

# kill -9 between checkpoints, restart, compare bitwise with an uninterrupted run
add_test(NAME program_restart
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases/restart.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/restart_work)
set_tests_properties(program_restart PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 600)

# the same with a pour, leveling, servo stages, [oedometer] and [[track]] (their runner state)
add_test(NAME program_restart_oedometer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases/oedometer_restart.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/restart_oedometer_work)
set_tests_properties(program_restart_oedometer PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 600)

# the same with parallel bonds ([bonds]: bond table, strengths and broken bonds through the checkpoint)
add_test(NAME program_restart_bonds
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases/bonds_restart.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/restart_bonds_work)
set_tests_properties(program_restart_bonds PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 600)

# the same with a granule built by the case ([[particles]] granule, not rebuilt on restart), bonded and pressed
add_test(NAME program_restart_granule
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases/granule_restart.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/restart_granule_work)
set_tests_properties(program_restart_granule PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 600)

# the examples run and write their outputs (Chung & Ooi within 1 % of Hertz theory)
add_test(NAME program_examples
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_examples.sh $<TARGET_FILE:granum> ${PROJECT_SOURCE_DIR}/examples
                 ${CMAKE_CURRENT_BINARY_DIR}/examples_work)
set_tests_properties(program_examples PROPERTIES LABELS example ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 900)

# runs chain: a pour's particles_final.csv loaded against the same walls and compressed
add_test(NAME program_chain
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/chain_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases/chain
                 ${CMAKE_CURRENT_BINARY_DIR}/chain_work)
set_tests_properties(program_chain PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)

# unit-slip warnings, effective pair values against the mixing rules (check and run.json)
granum_test(program_preflight unit preflight_test.cpp)
target_link_libraries(program_preflight PRIVATE granum::app)
target_compile_definitions(program_preflight PRIVATE GRANUM_PROGRAM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# every ```toml snippet in docs/ and every example passes `granum check`
add_test(NAME program_docs_snippets
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_docs_snippets.sh $<TARGET_FILE:granum> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/docs_snippets_work)
set_tests_properties(program_docs_snippets PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2")

# the [oedometer] load programme: generated stages, settled steps, seating, e0, exit 5 when missed
add_test(NAME program_oedometer_programme
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/oedometer_programme_test.sh $<TARGET_FILE:granum>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cases/oedometer_programme.toml ${CMAKE_CURRENT_BINARY_DIR}/oedometer_programme_work)
set_tests_properties(program_oedometer_programme PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)

# docs/case-file.md carries the key tables as `granum keys` prints them
add_test(NAME program_docs_keys
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_keys_test.sh $<TARGET_FILE:granum> ${PROJECT_SOURCE_DIR}/docs/case-file.md)
set_tests_properties(program_docs_keys PROPERTIES LABELS unit)

# signals, copied folders, edited inputs, older checkpoints, stale temporaries (issue 8)
add_test(NAME program_restart_isolation
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_isolation_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases
                 ${CMAKE_CURRENT_BINARY_DIR}/restart_isolation_work)
set_tests_properties(program_restart_isolation PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)

# blow-ups keep the last good and the blown-up step, and rank their causes (issue 8)
add_test(NAME program_blowup
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blowup_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases
                 ${CMAKE_CURRENT_BINARY_DIR}/blowup_work)
set_tests_properties(program_blowup PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)

# the key tables of [[wall]], [[particles]] and [[stage]] are what their readers accept
granum_test(program_object_keys unit object_keys_test.cpp)
target_link_libraries(program_object_keys PRIVATE granum::app)
# [crush]: one elastic sphere (Hertz fit, energy balance, exit 5 without breakage), a block of
# spheres (series Hertz, energy balance, SIGKILL + restart bitwise), a plate inside the granule
add_test(NAME program_crush
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crush_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases
                 ${CMAKE_CURRENT_BINARY_DIR}/crush_work)
set_tests_properties(program_crush PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 120)
# a bonded crush above the bonded critical step: warning, blow-up report, crush.csv kept
add_test(NAME program_crush_blowup
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crush_blowup_test.sh $<TARGET_FILE:granum>
                 ${CMAKE_CURRENT_SOURCE_DIR}/cases ${CMAKE_CURRENT_BINARY_DIR}/crush_blowup_work)
set_tests_properties(program_crush_blowup PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 120)
# granule files through run and check: a tiny granule built, saved, reloaded with the file's
# overlap tolerance and bonded alike; bad granule files and plates inside the granule; check's
# run-time estimate of a [crush] within a factor 3 of the measured run (issue 9)
add_test(NAME program_granule_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/granule_input_test.sh $<TARGET_FILE:granum> ${CMAKE_CURRENT_SOURCE_DIR}/cases
                 ${CMAKE_CURRENT_BINARY_DIR}/granule_input_work)
set_tests_properties(program_granule_input PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 180)
