# Run by `cmake --install` (app/python/CMakeLists.txt sets SPIN_PY_*): copies the built package into the
# site-packages that belongs to the install prefix, asking the interpreter the module is built for where its own
# are: the first of its site folders (site.getsitepackages() and the user site) inside the prefix, but not in its
# local/ subfolder (the prefix /usr must not install into /usr/local): /usr/local/lib/python3.11/dist-packages
# for the prefix /usr/local on Debian, the user site for ~/.local, a virtual environment's own. Another prefix
# gets PREFIX/lib/python3.X/site-packages (put it on PYTHONPATH). SPIN_PYTHON_INSTALL_DIR overrides it all.
get_filename_component(prefix "${CMAKE_INSTALL_PREFIX}" ABSOLUTE)
if(SPIN_PY_INSTALL_DIR)
  if(IS_ABSOLUTE "${SPIN_PY_INSTALL_DIR}")
    set(site "${SPIN_PY_INSTALL_DIR}")
  else()
    set(site "${prefix}/${SPIN_PY_INSTALL_DIR}")
  endif()
else()
  execute_process(
    COMMAND "${SPIN_PY_EXECUTABLE}" -c "
import os, site, sys
prefix = os.path.realpath(sys.argv[1])
folders = list(getattr(site, 'getsitepackages', lambda: [])()) + [site.getusersitepackages()]
for folder in folders:
    rel = os.path.relpath(os.path.realpath(folder), prefix)
    if not rel.startswith('..') and rel != '.' and not rel.startswith('local' + os.sep):
        print(os.path.join(prefix, rel))
        break
else:
    print(os.path.join(prefix, 'lib', 'python%d.%d' % sys.version_info[:2], 'site-packages'))
" "${prefix}"
    OUTPUT_VARIABLE site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE failed)
  if(failed OR NOT site)
    set(site "${prefix}/lib/python${SPIN_PY_VERSION}/site-packages")
  endif()
endif()
message(STATUS "Installing the spinpaint Python package into $ENV{DESTDIR}${site}")
file(INSTALL DESTINATION "${site}" TYPE DIRECTORY FILES "${SPIN_PY_PACKAGE}" PATTERN "__pycache__" EXCLUDE
     PATTERN "*.pyc" EXCLUDE)
