# Test support shared by the libraries' and services' tests. bolter_allocation_counter replaces
# the global operator new/delete of the binary that links it with counting ones (so give such a
# test its own binary): every no-allocation test of the per-tick paths.
add_library(bolter_allocation_counter STATIC src/allocation_counter.cpp)
target_include_directories(bolter_allocation_counter PUBLIC include)
bolter_warnings(bolter_allocation_counter)
# A temporary directory for one test (temp_dir.hpp), header only.
add_library(bolter_test_files INTERFACE)
add_library(bolter::test_files ALIAS bolter_test_files)
target_include_directories(bolter_test_files INTERFACE include)
