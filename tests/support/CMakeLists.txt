# What the tests and the benchmarks share, without GoogleTest: the generated meshes and rho fields
# (spin_test_support, on core only) and the headless ImGui context of the editor's tests (spin_test_imgui).
add_library(spin_test_support STATIC test_meshes.cpp)
target_include_directories(spin_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spin_test_support PUBLIC spin::core)
spin_warnings(spin_test_support)

if(SPIN_BUILD_GUI)
  add_library(spin_test_imgui STATIC headless_imgui.cpp)
  target_include_directories(spin_test_imgui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(spin_test_imgui PUBLIC PkgConfig::IMGUI)
  spin_warnings(spin_test_imgui)
endif()
