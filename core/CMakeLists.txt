# === core: numerics, meshes, files, the solver and its threads, in modules. No GL, GLM, GLFW or ImGui.
#
# Each module is a static library spin_NAME (SpinPaint::NAME when installed) in a folder of its own: its public
# headers in core/NAME/include/spin/NAME/ (included as "spin/NAME/header.h"), its sources and private headers in
# core/NAME/src/. It links the modules it DEPENDS on, each declared before it, so it sees their headers and no
# others (docs/architecture.md, "Modules").

# spin_module(NAME SOURCES file.cpp... [DEPENDS module...] [PUBLIC lib...] [PRIVATE lib...])
function(spin_module name)
  cmake_parse_arguments(PARSE_ARGV 1 M "" "" "SOURCES;DEPENDS;PUBLIC;PRIVATE")
  get_property(declared GLOBAL PROPERTY SPIN_MODULES)
  foreach(dep IN LISTS M_DEPENDS)
    if(NOT dep IN_LIST declared)
      message(FATAL_ERROR "core module ${name} depends on ${dep}, which is not a module declared before it")
    endif()
  endforeach()
  list(TRANSFORM M_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/)
  list(TRANSFORM M_DEPENDS PREPEND spin_ OUTPUT_VARIABLE deps)
  add_library(spin_${name} STATIC ${M_SOURCES})
  add_library(spin::${name} ALIAS spin_${name})
  set_target_properties(spin_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME spinpaint_${name})
  target_include_directories(spin_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src)
  target_compile_features(spin_${name} PUBLIC cxx_std_17)
  target_link_libraries(spin_${name} PUBLIC ${deps} ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  spin_warnings(spin_${name})
  if(SPIN_BUILD_PYTHON)
    # Linked into the Python extension, a shared object.
    set_target_properties(spin_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  install(TARGETS spin_${name} EXPORT SpinPaintTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${name}/include/spin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  set_property(GLOBAL APPEND PROPERTY SPIN_MODULES ${name})
  set_property(GLOBAL PROPERTY SPIN_MODULE_DEPENDS_${name} "${M_DEPENDS}")
endfunction()

# Header-only private dependencies stay out of the installed link interface; the libraries the static modules
# need at link time are found again by SpinPaintConfig.cmake.

# base: status, cancellation, memory, bounded reads, atomic writes, the version.
spin_module(base
  SOURCES status.cpp memory.cpp file_read.cpp atomic_write.cpp
  PUBLIC Threads::Threads)
configure_file(base/include/spin/base/version.h.in ${CMAKE_BINARY_DIR}/generated/include/spin/base/version.h @ONLY)
target_include_directories(spin_base PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated/include>)
install(FILES ${CMAKE_BINARY_DIR}/generated/include/spin/base/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spin/base)

# mesh: the polygon model of an OBJ file, the triangle mesh built from it and its problems, repair, geometry
# (cotan Laplacian, quasi-conformal error, similarity fitting), generated meshes, decimation, picking (ray casts,
# the BVH) and the stand-in drawn while the view moves.
spin_module(mesh
  SOURCES obj_model.cpp mesh_problems.cpp tri_mesh.cpp polygon_triangulation.cpp geometry.cpp mesh_repair.cpp
          primitives.cpp decimate.cpp raycast.cpp bvh.cpp stand_in.cpp
  DEPENDS base
  PUBLIC Eigen3::Eigen)

# numerics: quaternions, the Dirac operators and their assembly, E's quaternion Cholesky factor (on CHOLMOD's
# analysis), huge-page buffers, and the bound on CHOLMOD's OpenMP threads.
spin_module(numerics
  SOURCES dirac.cpp cholmod_threads.cpp quaternion_cholesky.cpp huge_buffer.cpp lanczos.cpp
  DEPENDS mesh base
  PRIVATE spin_cholmod LAPACK::LAPACK BLAS::BLAS)

# io: mesh files (OBJ with its materials, PLY, STL, OFF, glTF; read, and OBJ, PLY, glb written), images (checked before decoding, PNG written), rho
# images and files, boundary tangent files, the demo assets.
spin_module(io
  SOURCES obj_io.cpp obj_scan.cpp obj_write.cpp image.cpp rho_source.cpp tangent_file.cpp demo_assets.cpp
          mesh_io.cpp ply_read.cpp ply_write.cpp stl_read.cpp off_read.cpp gltf_read.cpp gltf_write.cpp
  DEPENDS mesh base
  PRIVATE tinyobjloader::tinyobjloader_double ${STB_LIBRARY} PNG::PNG)
target_include_directories(spin_io SYSTEM PRIVATE ${STB_INCLUDE_DIR} ${TINYGLTF_INCLUDE_DIR})

# solver: SpinSolver (its variants, boundary conditions, parts, the multiresolution preview, the ordering cache)
# and the paper's applications around it, which the CLI and the editor share: projection, the Dirac spectrum,
# Willmore flow, the rho filters and the boundary edits.
spin_module(solver
  SOURCES spin_solver.cpp variants.cpp variant_standard.cpp variant_generalized.cpp variant_spinxform.cpp
          spin_solver_boundary.cpp spin_solver_parts.cpp spin_solver_kernel.cpp boundary_schur.cpp
          proxy_preview.cpp ordering_cache.cpp projection.cpp dirac_spectrum.cpp willmore.cpp rho_filters.cpp
          boundary_edit.cpp
  DEPENDS numerics mesh base
  PRIVATE $<BUILD_INTERFACE:Spectra::Spectra> spin_cholmod LAPACK::LAPACK BLAS::BLAS
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# editing: the brush (dabs, falloffs, stroke spacing, the mask's painting). The editor's alone: only app/src links it.
spin_module(editing
  SOURCES brush.cpp
  DEPENDS mesh base)

# jobs: the solver's thread (SolverWorker: solves, previews, reconstructions, projections) and the background
# tasks (TaskWorker). The editor's alone: only app/src links it.
spin_module(jobs
  SOURCES solver_worker.cpp task_worker.cpp
  DEPENDS solver mesh base)

# core: every module, for a program that takes the whole core (the tests; SpinPaint::core of the installed
# package).
add_library(spin_core INTERFACE)
add_library(spin::core ALIAS spin_core)
add_library(SpinPaint::core ALIAS spin_core) # the installed package's name, the same in the build tree
set_target_properties(spin_core PROPERTIES EXPORT_NAME core)
get_property(spin_modules GLOBAL PROPERTY SPIN_MODULES)
list(TRANSFORM spin_modules PREPEND spin_ OUTPUT_VARIABLE spin_module_targets)
target_link_libraries(spin_core INTERFACE ${spin_module_targets})
install(TARGETS spin_core EXPORT SpinPaintTargets)
