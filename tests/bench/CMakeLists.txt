find_package(benchmark REQUIRED)
add_executable(spin_bench_solver bench_solver.cpp)
target_link_libraries(spin_bench_solver PRIVATE spin::core benchmark::benchmark)
spin_warnings(spin_bench_solver)

if(SPIN_BUILD_GUI)
  add_executable(spin_bench_render bench_render.cpp)
  target_link_libraries(spin_bench_render PRIVATE spin::render spin_headless benchmark::benchmark)
  spin_warnings(spin_bench_render)
endif()

add_executable(spin_bench_commands bench_commands.cpp)
target_link_libraries(spin_bench_commands PRIVATE spin::core benchmark::benchmark)
spin_warnings(spin_bench_commands)
