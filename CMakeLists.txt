cmake_minimum_required(VERSION 3.18)
project(SpinPaint VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Every target is C++17 (spin_cli_tests once got the compiler's default, which clang's is not).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SPIN_BUILD_TESTS "Build the test suite" ON)
option(SPIN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SPIN_BUILD_GUI "Build the renderer, the editor and the headless (OSMesa) render path" ON)
set(SPIN_SANITIZE "" CACHE STRING "Build everything with sanitizers: thread (scripts/tsan.sh), address,undefined (scripts/asan.sh)")
if(SPIN_SANITIZE)
  add_compile_options(-fsanitize=${SPIN_SANITIZE} -fno-omit-frame-pointer -g1) # line tables: reports name file and line
  add_link_options(-fsanitize=${SPIN_SANITIZE})
endif()
option(SPIN_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)
if(SPIN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
# The Python module (app/python/): on by default, off in the sanitizer and fuzzing builds (an uninstrumented
# interpreter cannot load an instrumented module without preloading the runtime).
if(SPIN_SANITIZE OR SPIN_FUZZ)
  set(SPIN_BUILD_PYTHON_DEFAULT OFF)
else()
  set(SPIN_BUILD_PYTHON_DEFAULT ON)
endif()
option(SPIN_BUILD_PYTHON "Build the spinpaint Python module into build/python (pybind11, docs/python.md)"
       ${SPIN_BUILD_PYTHON_DEFAULT})

# === Dependencies: Debian packages only, found, never downloaded
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spectra REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# glTF: tinygltf's header (libtinygltf-dev), compiled into core/io (TINYGLTF_IMPLEMENTATION in gltf_read.cpp) so
# the sanitizers and fuzzers instrument it; Debian's libtinygltf.so is not linked (docs/formats.md).
find_package(TinyGLTF REQUIRED)
get_target_property(TINYGLTF_INCLUDE_DIR TinyGLTF::TinyGLTF INTERFACE_INCLUDE_DIRECTORIES)
find_package(Threads REQUIRED)
# libpng for 16-bit grayscale PNGs of rho (stb_image_write writes 8 bits only; stb_image reads 16).
find_package(PNG REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)

# CHOLMOD (SuiteSparse 5.x ships no CMake config): headers, library and its BLAS.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
find_package(LAPACK REQUIRED) # zpotrf for the quaternion factorisation's diagonal blocks
find_package(BLAS REQUIRED) # OpenBLAS through Debian's alternatives: CHOLMOD's and Eigen's (EIGEN_USE_BLAS) BLAS
add_library(spin_cholmod INTERFACE)
target_include_directories(spin_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(spin_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})

# Warnings per target, never global.
function(spin_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# The layers' rules, checked include by include by the Layers test (tests/layers/check_layers.sh; the core's
# modules record their own in core/CMakeLists.txt). spin_layer(FOLDER MODULE... [SEARCH DIR...]): the files under
# FOLDER include the headers of these core modules (and spin/render/ where "render" is named) and no others, and
# their quoted includes are beside them or in the SEARCH folders. spin_forbid(FOLDER REGEX): no file under FOLDER
# includes a <header> that matches REGEX.
function(spin_layer folder)
  cmake_parse_arguments(PARSE_ARGV 1 L "" "" "SEARCH")
  list(JOIN L_UNPARSED_ARGUMENTS " " modules)
  list(JOIN L_SEARCH " " search)
  set_property(GLOBAL APPEND PROPERTY SPIN_LAYER_RULES "layer ${folder} ${modules} -- ${search}")
endfunction()
function(spin_forbid folder regex)
  set_property(GLOBAL APPEND PROPERTY SPIN_LAYER_RULES "forbid ${folder} ${regex}")
endfunction()

# === core: numerics, meshes, files, the solver and its threads, in modules (core/CMakeLists.txt).
add_subdirectory(core)
spin_forbid(core "^(GL/|GLFW/|glm/|imgui|osmesa)") # no OpenGL, GLFW, GLM, ImGui or OSMesa

# === render: OpenGL 3.3 core drawing into the current context. No GLFW, ImGui or OSMesa.
if(SPIN_BUILD_GUI)
  find_package(PkgConfig REQUIRED)
  find_package(glm REQUIRED)
  find_package(OpenGL REQUIRED)
  pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

  set(SPIN_SHADERS
    ${PROJECT_SOURCE_DIR}/shaders/colormap.glsl
    ${PROJECT_SOURCE_DIR}/shaders/mesh.vert
    ${PROJECT_SOURCE_DIR}/shaders/mesh.frag
    ${PROJECT_SOURCE_DIR}/shaders/overlay.vert
    ${PROJECT_SOURCE_DIR}/shaders/overlay.frag
    ${PROJECT_SOURCE_DIR}/shaders/lines.vert
    ${PROJECT_SOURCE_DIR}/shaders/lines.frag)
  string(REPLACE ";" "|" SPIN_SHADER_LIST "${SPIN_SHADERS}") # a list would split into several arguments
  add_custom_command(
    OUTPUT ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp -DSOURCES=${SPIN_SHADER_LIST}
            -P ${PROJECT_SOURCE_DIR}/render/embed_shaders.cmake
    VERBATIM
    DEPENDS ${SPIN_SHADERS} ${PROJECT_SOURCE_DIR}/render/embed_shaders.cmake
    COMMENT "Embedding shaders")
  add_library(spin_render STATIC
    render/src/camera.cpp
    render/src/renderer.cpp
    render/src/renderer_materials.cpp
    ${CMAKE_BINARY_DIR}/generated/embedded_shaders.cpp)
  add_library(spin::render ALIAS spin_render)
  target_include_directories(spin_render PUBLIC render/include PRIVATE render/src)
  # Each executable brings its own GL provider (libGL for the editor, libOSMesa headless); never both.
  target_compile_definitions(spin_render PRIVATE GL_GLEXT_PROTOTYPES)
  # The meshes it draws (and their stand-ins), the images it reads and writes: nothing of the solver, the
  # editing tools or the jobs.
  target_link_libraries(spin_render PUBLIC spin::mesh glm::glm PRIVATE spin::io ${STB_LIBRARY})
  target_include_directories(spin_render SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  spin_warnings(spin_render)
  spin_layer(render render base mesh io SEARCH render/src)
  spin_forbid(render "^(GLFW/|imgui|GL/osmesa)")

  # Headless OpenGL 3.3 core contexts through OSMesa: the CLI's render command and the picture tests.
  add_library(spin_headless STATIC app/headless/osmesa_context.cpp)
  target_include_directories(spin_headless PUBLIC app/headless)
  target_link_libraries(spin_headless PUBLIC PkgConfig::OSMESA)
  spin_warnings(spin_headless)
endif()

# === CLI
add_executable(spinpaint-cli
  app/cli/main.cpp
  app/cli/cli.cpp
  app/cli/cmd_apply.cpp
  app/cli/cmd_filter.cpp
  app/cli/cmd_flow.cpp
  app/cli/cmd_generate.cpp
  app/cli/cmd_info.cpp
  app/cli/cmd_repair.cpp
  app/cli/cmd_project.cpp
  app/cli/cmd_spectrum.cpp
  app/cli/cmd_stats.cpp
  app/cli/cmd_validate.cpp
  app/cli/validate_boundary.cpp
  app/common/huge_page_heap.cpp)
target_include_directories(spinpaint-cli PRIVATE app/common)
# The solver and the files; never the editor's modules (editing, jobs).
target_link_libraries(spinpaint-cli PRIVATE spin::solver spin::io nlohmann_json::nlohmann_json)
if(SPIN_BUILD_GUI)
  target_sources(spinpaint-cli PRIVATE app/cli/render_command.cpp app/cli/cmd_render.cpp)
  target_link_libraries(spinpaint-cli PRIVATE spin::render spin_headless)
  target_compile_definitions(spinpaint-cli PRIVATE SPIN_HAVE_RENDER=1)
endif()
spin_warnings(spinpaint-cli)
spin_layer(app/cli render base mesh io solver SEARCH app/common app/headless)
spin_forbid(app/cli "^(GLFW/|imgui)")
spin_layer(app/common)
spin_layer(app/headless)

# === The Python module `spinpaint` (app/python/): build/python/spinpaint, importable with PYTHONPATH=build/python
if(SPIN_BUILD_PYTHON)
  add_subdirectory(app/python)
endif()
# It links spin_core, so it may include any core module (all in core_api.h), but nothing of render/ or app/.
spin_layer(app/python base mesh numerics io solver editing jobs)
spin_forbid(app/python "^(GL/|GLFW/|glm/|imgui|osmesa)")

# === The editor: GLFW + Dear ImGui glue around render and core.
if(SPIN_BUILD_GUI)
  # The editor's document and panels, without a window: shared by the executable and the UI tests.
  # It draws only through spin_render and links no GL library of its own: the executable brings libGL, the
  # tests and benchmarks OSMesa.
  add_library(spin_editor STATIC
    app/src/actions.cpp
    app/src/dialogs.cpp
    app/src/document.cpp
    app/src/editor.cpp
    app/src/editor_export.cpp
    app/src/editor_ui.cpp
    app/src/file_dialog.cpp
    app/src/keymap.cpp
    app/src/preferences.cpp
    app/src/messages.cpp
    app/src/script.cpp
    app/src/script_commands.cpp
    app/src/session.cpp
    app/src/session_json.cpp
    app/src/session_section.cpp
    app/src/session_controller.cpp
    app/src/solve_controller.cpp
    app/src/ui_widgets.cpp
    app/src/viewport.cpp
    app/src/stand_in_display.cpp
    app/src/panels/help_window.cpp
    app/src/panels/preferences_window.cpp
    app/src/panels/inspector.cpp
    app/src/panels/messages_window.cpp
    app/src/panels/modals.cpp
    app/src/panels/scene_labels.cpp
    app/src/panels/solve_summary.cpp
    app/src/panels/status_bar.cpp
    app/src/tools/brush_tool.cpp
    app/src/tools/bump_tool.cpp
    app/src/tools/display_panel.cpp
    app/src/tools/filters_tool.cpp
    app/src/tools/flow_tool.cpp
    app/src/tools/mask_tool.cpp
    app/src/tools/projection_tool.cpp
    app/src/tools/rho_source_tool.cpp
    app/src/tools/solver_panel.cpp
    app/src/tools/spectrum_tool.cpp
    app/src/tools/boundary_tool.cpp
    app/src/tools/mesh_problems_tool.cpp
    app/src/tools/boundary_tool_view.cpp
    app/src/tools/boundary_tool_script.cpp
    app/src/tools/boundary_tool_session.cpp)
  target_include_directories(spin_editor PUBLIC app/src)
  # GLFW's header for its key codes only (keys.h); nothing of GLFW is linked here.
  target_include_directories(spin_editor PRIVATE ${GLFW_INCLUDE_DIRS})
  # The only target that links the editor's modules: editing (the brush) and jobs (the solver's and background
  # threads).
  target_link_libraries(spin_editor PUBLIC spin::render spin::editing spin::jobs spin::solver spin::io PkgConfig::IMGUI
                                    PRIVATE nlohmann_json::nlohmann_json)
  spin_warnings(spin_editor)
  add_executable(spinpaint app/src/main.cpp app/common/huge_page_heap.cpp app/common/data_dir.cpp)
  target_include_directories(spinpaint PRIVATE app/common)
  target_link_libraries(spinpaint PRIVATE spin_editor PkgConfig::GLFW OpenGL::GL)
  spin_warnings(spinpaint)
endif()

# === Install: the programs, the demo, the desktop entry, the core library with its headers and a CMake package
# (find_package(SpinPaint) + SpinPaint::core). The build tree mirrors the installed layout: the programs find the
# demo at BIN/../share/spinpaint in both (app/common/data_dir.h).
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/spinpaint)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/assets/demo ${CMAKE_BINARY_DIR}/share/spinpaint/demo SYMBOLIC)
install(TARGETS spinpaint-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(SPIN_BUILD_GUI)
  install(TARGETS spinpaint RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES assets/desktop/spinpaint.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES assets/desktop/spinpaint.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages)
  install(FILES assets/desktop/spinpaint.png DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/256x256/apps)
endif()
install(DIRECTORY assets/demo DESTINATION ${CMAKE_INSTALL_DATADIR}/spinpaint)
# The core's modules and their headers are installed by core/CMakeLists.txt.
install(TARGETS spin_cholmod EXPORT SpinPaintTargets)
set_target_properties(spin_cholmod PROPERTIES EXPORT_NAME cholmod)
set(SPIN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/SpinPaint)
install(EXPORT SpinPaintTargets NAMESPACE SpinPaint:: DESTINATION ${SPIN_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(core/cmake/SpinPaintConfig.cmake.in ${CMAKE_BINARY_DIR}/SpinPaintConfig.cmake
                              INSTALL_DESTINATION ${SPIN_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/SpinPaintConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/SpinPaintConfig.cmake ${CMAKE_BINARY_DIR}/SpinPaintConfigVersion.cmake
        DESTINATION ${SPIN_CMAKE_DIR})

# === Tests
if(SPIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPIN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
