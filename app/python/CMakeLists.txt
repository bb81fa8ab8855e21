# The `spinpaint` Python module (docs/python.md): a pybind11 extension `spinpaint._core` over spin_core and the pure
# Python package around it, laid out in the build tree as it is installed: build/python/spinpaint/{__init__.py, ...,
# _core.cpython-*.so}, so `PYTHONPATH=build/python python3 -c "import spinpaint"` works after the build.
#
# The interpreter: Debian's /usr/bin/python3 when it exists (a pyenv or conda `python3` first on PATH usually lacks
# numpy, and an extension only loads into the interpreter it was built for); -DPython3_EXECUTABLE=... chooses
# another. Found with CMake's FindPython3, then pybind11's CONFIG package, which follows that interpreter.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the spinpaint module is built for")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "The spinpaint Python module needs python3-dev and pybind11-dev (and python3-numpy, "
                      "python3-pytest for its tests): bash scripts/setup.sh installs them; or configure with "
                      "-DSPIN_BUILD_PYTHON=OFF")
endif()

set(SPIN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Where the spinpaint package is built (PYTHONPATH)")
set(SPIN_PYTHON_PACKAGE_FILES __init__.py errors.py mesh.py solver.py tools.py)

pybind11_add_module(spinpaint_python MODULE NO_EXTRAS # no LTO: the core is not built with it
  module.cpp
  arrays.cpp
  interrupt.cpp
  bind_mesh.cpp
  bind_solver.cpp
  bind_tools.cpp)
set_target_properties(spinpaint_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${SPIN_PYTHON_DIR}/spinpaint)
target_link_libraries(spinpaint_python PRIVATE spin::core)
target_compile_definitions(spinpaint_python PRIVATE SPIN_VERSION_STRING="${PROJECT_VERSION}")
spin_warnings(spinpaint_python)

# The pure-Python files, copied beside the extension whenever they change.
set(copied)
foreach(f ${SPIN_PYTHON_PACKAGE_FILES})
  add_custom_command(OUTPUT ${SPIN_PYTHON_DIR}/spinpaint/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/spinpaint/${f}
                             ${SPIN_PYTHON_DIR}/spinpaint/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/spinpaint/${f} VERBATIM)
  list(APPEND copied ${SPIN_PYTHON_DIR}/spinpaint/${f})
endforeach()
add_custom_target(spinpaint_python_files ALL DEPENDS ${copied})
add_dependencies(spinpaint_python spinpaint_python_files)

# Install: into the interpreter's own site-packages that the prefix holds (the default /usr/local on Debian:
# /usr/local/lib/python3.11/dist-packages; --prefix ~/.local: the user site; a virtual environment's prefix), else
# PREFIX/lib/python3.X/site-packages. -DSPIN_PYTHON_INSTALL_DIR=DIR (relative to the prefix, or absolute) chooses
# the folder instead. Decided at install time, when --prefix is known (install_python.cmake).
set(SPIN_PYTHON_INSTALL_DIR "" CACHE STRING
    "Where cmake --install puts the spinpaint package (default: the prefix's site-packages, docs/python.md)")
install(CODE "
  set(SPIN_PY_PACKAGE \"${SPIN_PYTHON_DIR}/spinpaint\")
  set(SPIN_PY_EXECUTABLE \"${Python3_EXECUTABLE}\")
  set(SPIN_PY_VERSION \"${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}\")
  set(SPIN_PY_INSTALL_DIR \"${SPIN_PYTHON_INSTALL_DIR}\")
  include(\"${CMAKE_CURRENT_SOURCE_DIR}/install_python.cmake\")")
