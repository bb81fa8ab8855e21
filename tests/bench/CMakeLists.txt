# The generated meshes and rho fields come from tests/support (spin_test_support), as the tests' do, and
# bench_editor's ImGui context (spin_test_imgui).
find_package(benchmark REQUIRED)
add_executable(spin_bench_solver bench_solver.cpp)
target_link_libraries(spin_bench_solver PRIVATE spin::core spin_cholmod spin_test_support benchmark::benchmark)
spin_warnings(spin_bench_solver)

if(SPIN_BUILD_GUI)
  add_executable(spin_bench_render bench_render.cpp)
  target_link_libraries(spin_bench_render PRIVATE spin::render spin_headless spin_test_support benchmark::benchmark)
  spin_warnings(spin_bench_render)
  add_executable(spin_bench_editor bench_editor.cpp)
  target_link_libraries(spin_bench_editor PRIVATE spin_editor spin_headless spin_test_imgui benchmark::benchmark)
  spin_warnings(spin_bench_editor)
  add_executable(spin_bench_latency bench_latency.cpp)
  target_link_libraries(spin_bench_latency PRIVATE spin::render spin::core spin_headless spin_test_support
                        benchmark::benchmark)
  spin_warnings(spin_bench_latency)
endif()

add_executable(spin_bench_commands bench_commands.cpp)
target_link_libraries(spin_bench_commands PRIVATE spin::core spin_test_support benchmark::benchmark)
spin_warnings(spin_bench_commands)

add_executable(spin_bench_boundary bench_boundary.cpp)
target_link_libraries(spin_bench_boundary PRIVATE spin::core spin_test_support benchmark::benchmark)
spin_warnings(spin_bench_boundary)

set(SPIN_BENCHMARKS spin_bench_solver spin_bench_commands spin_bench_boundary)
if(SPIN_BUILD_GUI)
  list(APPEND SPIN_BENCHMARKS spin_bench_render spin_bench_editor spin_bench_latency)
endif()
add_custom_target(benchmarks DEPENDS ${SPIN_BENCHMARKS})
