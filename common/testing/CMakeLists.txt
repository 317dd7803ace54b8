# Test support shared by the libraries' and services' tests. bolter_allocation_counter replaces
# the global operator new/delete of the binary that links it with counting ones (so give such a
# test its own binary): every no-allocation test of the per-tick paths.
add_library(bolter_allocation_counter STATIC src/allocation_counter.cpp)
target_include_directories(bolter_allocation_counter PUBLIC include)
bolter_warnings(bolter_allocation_counter)
