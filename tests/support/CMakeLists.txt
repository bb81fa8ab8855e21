# What the tests and the benchmarks share, without GoogleTest: the generated meshes and rho fields
# (spin_test_support, on core only).
add_library(spin_test_support STATIC test_meshes.cpp)
target_include_directories(spin_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spin_test_support PUBLIC spin::core)
spin_warnings(spin_test_support)

