granum_test(verify_impact verify impact_test.cpp)
