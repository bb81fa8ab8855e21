find_package(GTest REQUIRED)

# The meshes and rho fields the tests and benchmarks share (no GoogleTest), and the editor tests' headless ImGui.
add_subdirectory(support)

# Reference data of the paper's research code (SpinXForm) lives beside the project, never inside it.
get_filename_component(SPIN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

add_executable(spin_core_tests
  core/test_main.cpp
  core/test_obj_io.cpp
  core/test_obj_write.cpp
  core/test_mesh_formats.cpp
  core/test_mesh_formats_errors.cpp
  core/test_tri_mesh.cpp
  core/test_mesh_repair.cpp
  core/test_parts.cpp
  core/test_atomic_write.cpp
  core/test_file_read.cpp
  core/test_geometry.cpp
  core/test_dirac.cpp
  core/test_spin_solver.cpp
  core/test_variants.cpp
  core/test_rho_source.cpp
  core/test_reference.cpp
  core/test_rho_filters.cpp
  core/test_dirac_spectrum.cpp
  core/test_boundary.cpp
  core/test_boundary_edit.cpp
  core/test_projection.cpp
  core/test_willmore.cpp
  core/test_brush.cpp
  core/test_bvh.cpp
  core/test_proxy_preview.cpp
  core/test_stand_in.cpp
  core/test_ordering_cache.cpp
  core/test_lanczos.cpp
  core/test_quaternion_cholesky.cpp
  core/test_cholmod_threads.cpp
  core/test_coarse_parts.cpp
  core/test_polygon_triangulation.cpp
)
find_package(ZLIB REQUIRED)
target_link_libraries(spin_core_tests PRIVATE spin::core spin_test_support GTest::gtest ${STB_LIBRARY} ZLIB::ZLIB)
if(SPIN_SANITIZE)
  target_compile_definitions(spin_core_tests PRIVATE SPIN_SANITIZED=1)
endif()
target_include_directories(spin_core_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_compile_definitions(spin_core_tests PRIVATE
  SPIN_SHARED_DIR="${SPIN_SHARED_DIR}"
  SPIN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_include_directories(spin_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
# test_lanczos.cpp is a white-box test of the solver's internal header.
target_include_directories(spin_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/solver/src)
target_link_libraries(spin_core_tests PRIVATE spin_cholmod)
spin_warnings(spin_core_tests)
include(GoogleTest)
gtest_discover_tests(spin_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# The solver thread's tests on their own, so scripts/tsan.sh can build just them under ThreadSanitizer.
add_executable(spin_worker_tests core/test_main.cpp core/test_solver_worker.cpp core/test_task_worker.cpp)
target_link_libraries(spin_worker_tests PRIVATE spin::core spin_test_support GTest::gtest)
target_compile_definitions(spin_worker_tests PRIVATE SPIN_SHARED_DIR="${SPIN_SHARED_DIR}"
  SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_include_directories(spin_worker_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
spin_warnings(spin_worker_tests)
gtest_discover_tests(spin_worker_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# What each reader costs in memory, counted by the executable's own operator new: not in sanitizer builds, whose
# allocators own operator new.
if(NOT SPIN_SANITIZE)
  add_executable(spin_reader_cost_tests core/test_main.cpp core/heap_counter.cpp core/test_reader_cost.cpp)
  target_link_libraries(spin_reader_cost_tests PRIVATE spin::core spin_test_support GTest::gtest)
  target_compile_definitions(spin_reader_cost_tests PRIVATE SPIN_SHARED_DIR="${SPIN_SHARED_DIR}"
    SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  target_include_directories(spin_reader_cost_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
  spin_warnings(spin_reader_cost_tests)
  gtest_discover_tests(spin_reader_cost_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endif()

# CLI end-to-end tests: exit codes, no partial outputs, JSON keys.
add_executable(spin_cli_tests cli/test_cli.cpp cli/test_cli_errors.cpp cli/test_cli_formats.cpp)
target_link_libraries(spin_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(spin_cli_tests PRIVATE
  SPIN_CLI="$<TARGET_FILE:spinpaint-cli>"
  SPIN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(spin_cli_tests spinpaint-cli)
if(SPIN_BUILD_GUI)
  target_compile_definitions(spin_cli_tests PRIVATE SPIN_HAVE_RENDER=1)
endif()
spin_warnings(spin_cli_tests)
gtest_discover_tests(spin_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# The benchmarks are not in the default build (scripts/test.sh need not wait for them): the `benchmarks` target
# builds them all (scripts/bench.sh).
if(SPIN_BUILD_BENCHMARKS)
  add_subdirectory(bench EXCLUDE_FROM_ALL)
endif()

# Picture tests through OSMesa (headless): golden images with tolerances.
if(SPIN_BUILD_GUI)
  add_executable(spin_render_tests render/test_render.cpp render/test_export_roundtrip.cpp)
  target_link_libraries(spin_render_tests PRIVATE spin::render spin::core spin_headless GTest::gtest_main ${STB_LIBRARY})
  target_include_directories(spin_render_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  target_compile_definitions(spin_render_tests PRIVATE
    SPIN_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/render/golden"
    SPIN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  spin_warnings(spin_render_tests)
  gtest_discover_tests(spin_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS headless)
endif()

# The editor driven headless: ImGui frames with synthetic input, no window and no GL context.
if(SPIN_BUILD_GUI)
  add_executable(spin_ui_tests ui/test_editor.cpp ui/test_editor_sessions.cpp ui/test_script_files.cpp ui/test_filters_mask.cpp ui/test_bump_tool.cpp ui/test_projection_tool.cpp ui/test_flow_tool.cpp ui/test_spectrum_tool.cpp ui/test_boundary_tool.cpp ui/test_mesh_problems_tool.cpp ui/test_stand_in_view.cpp ui/test_model_scale.cpp ui/test_keymap.cpp ui/test_papercuts.cpp ui/test_hostile_inputs.cpp ui/test_session_layouts.cpp ui/test_sample_tool.cpp ui/sample_tool.cpp)
  # The editor brings no GL library: OSMesa provides the GL entry points (most of these tests draw nothing).
  target_link_libraries(spin_ui_tests PRIVATE spin_editor spin_headless spin_test_support spin_test_imgui
    GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(spin_ui_tests PRIVATE SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    SPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  spin_warnings(spin_ui_tests)
  gtest_discover_tests(spin_ui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ui)
endif()
# The editor's readers (sessions, scripts) measured the same way: not in sanitizer builds.
if(SPIN_BUILD_GUI AND NOT SPIN_SANITIZE)
  add_executable(spin_app_reader_cost_tests core/test_main.cpp core/heap_counter.cpp ui/test_reader_cost_app.cpp)
  target_link_libraries(spin_app_reader_cost_tests PRIVATE spin_editor spin_headless GTest::gtest)
  target_compile_definitions(spin_app_reader_cost_tests PRIVATE SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  target_include_directories(spin_app_reader_cost_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
  spin_warnings(spin_app_reader_cost_tests)
  gtest_discover_tests(spin_app_reader_cost_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ui)
endif()
if(SPIN_BUILD_GUI)
  add_executable(spin_window_tests ui/test_editor_window.cpp)
  target_link_libraries(spin_window_tests PRIVATE spin::core GTest::gtest_main ${STB_LIBRARY})
  target_include_directories(spin_window_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  target_compile_definitions(spin_window_tests PRIVATE SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    SPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPIN_EDITOR="$<TARGET_FILE:spinpaint>")
  add_dependencies(spin_window_tests spinpaint)
  spin_warnings(spin_window_tests)
  gtest_discover_tests(spin_window_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ui RUN_SERIAL TRUE)
  # The paper's tools in a real window, driven by scripts (and compared with the CLI).
  add_executable(spin_tools_window_tests ui/test_tools_window.cpp ui/test_boundary_window.cpp ui/test_problems_window.cpp
    ui/test_model_families_window.cpp)
  target_link_libraries(spin_tools_window_tests PRIVATE spin::core GTest::gtest_main ${STB_LIBRARY})
  target_include_directories(spin_tools_window_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  target_compile_definitions(spin_tools_window_tests PRIVATE SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    SPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPIN_EDITOR="$<TARGET_FILE:spinpaint>"
    SPIN_CLI="$<TARGET_FILE:spinpaint-cli>")
  add_dependencies(spin_tools_window_tests spinpaint spinpaint-cli)
  spin_warnings(spin_tools_window_tests)
  gtest_discover_tests(spin_tools_window_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ui RUN_SERIAL TRUE)
endif()

# The installed package (cmake --install), used from a project of its own with find_package(SpinPaint).
add_test(NAME Install.ProgramsDemoAndAConsumerProject
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/tmp/install ${PROJECT_VERSION})
set_tests_properties(Install.ProgramsDemoAndAConsumerProject PROPERTIES LABELS install TIMEOUT 300)

# The layers and the core's modules, include by include: the rules of core/CMakeLists.txt (each module and the
# modules it depends on) and of spin_layer() / spin_forbid() in the root CMakeLists.txt, written as a table for
# tests/layers/check_layers.sh; and the check itself, on a made-up tree whose wrong includes it must name.
get_property(spin_modules GLOBAL PROPERTY SPIN_MODULES)
set(spin_layer_table "")
foreach(module IN LISTS spin_modules)
  get_property(depends GLOBAL PROPERTY SPIN_MODULE_DEPENDS_${module})
  list(JOIN depends " " depends)
  string(APPEND spin_layer_table "module ${module} ${depends}\n")
endforeach()
get_property(spin_layer_rules GLOBAL PROPERTY SPIN_LAYER_RULES)
foreach(rule IN LISTS spin_layer_rules)
  string(APPEND spin_layer_table "${rule}\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/layers.txt "${spin_layer_table}")
add_test(NAME Layers.EveryIncludeRunsDownward
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/layers.txt)
add_test(NAME Layers.TheCheckNamesIncludesThatRunUp
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.sh --self-test ${CMAKE_CURRENT_BINARY_DIR}/tmp/layers)
set_tests_properties(Layers.EveryIncludeRunsDownward Layers.TheCheckNamesIncludesThatRunUp PROPERTIES LABELS layers)

# The documentation against the code (docs/cli.md, docs/scripting.md, the README's length and demo output).
if(SPIN_BUILD_GUI)
  add_executable(spin_docs_tests docs/test_docs.cpp)
  target_link_libraries(spin_docs_tests PRIVATE spin_editor spin_headless GTest::gtest_main)
  target_compile_definitions(spin_docs_tests PRIVATE SPIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPIN_CLI="$<TARGET_FILE:spinpaint-cli>" SPIN_EDITOR="$<TARGET_FILE:spinpaint>"
    SPIN_VERSION="${PROJECT_VERSION}" SPIN_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  add_dependencies(spin_docs_tests spinpaint-cli spinpaint)
  spin_warnings(spin_docs_tests)
  gtest_discover_tests(spin_docs_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS docs)
endif()

# The Python module's tests (pytest, tests/python; docs/python.md): one CTest test per file, with the interpreter
# the module is built for, the build tree's package and the CLI they compare with. The timed ones run alone.
if(SPIN_BUILD_PYTHON)
  foreach(name arrays cli_equality cancel solver mesh_io mesh_formats tools examples docstrings)
    add_test(NAME Python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${name}.py)
    set_tests_properties(Python.${name} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${SPIN_PYTHON_DIR};SPINPAINT_CLI=$<TARGET_FILE:spinpaint-cli>;SPINPAINT_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  set_tests_properties(Python.cancel Python.solver PROPERTIES RUN_SERIAL TRUE)
endif()
