add_executable(iblab_tests test_main.cpp)
