mimic_add_test(test_core SOURCES atomic_file_test.cpp laplacian_test.cpp DEPS mimic_core mimic_geometry)
