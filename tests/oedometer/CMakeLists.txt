granum_test(verify_oedometer_lattice verify lattice_test.cpp)
granum_test(verify_packing verify packing_test.cpp)
granum_test(unit_oedometer_analysis unit analysis_test.cpp)
