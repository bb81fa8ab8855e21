find_package(benchmark REQUIRED)
add_executable(spin_bench_solver bench_solver.cpp)
target_link_libraries(spin_bench_solver PRIVATE spin::core benchmark::benchmark)
spin_warnings(spin_bench_solver)
