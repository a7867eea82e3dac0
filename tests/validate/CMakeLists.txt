# Long validation runs (label validate), kept out of `make test`; run with `make validate` or
#   ctest --test-dir build/release -L validate --output-on-failure
# Independent-code check of the oedometer against LIGGGHTS 3.8 (skips when `liggghts` is absent).
granum_test(validate_oedometer_liggghts validate oedometer_vs_liggghts.cpp)
set_tests_properties(validate_oedometer_liggghts PROPERTIES TIMEOUT 1800)
# The granule builder at the paper's size: 2,000 and 22,000 primaries, D = 2 mm, porosity 0.4.
granum_test(validate_granule_build validate granule_build.cpp)
set_tests_properties(validate_granule_build PROPERTIES TIMEOUT 3600)
