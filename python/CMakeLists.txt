# The Python extension module `aags` (issue 6; docs/PYTHON.md), built with Debian's
# pybind11 for /usr/bin/python3 and written to <build>/python/aags*.so, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import aags"
# works straight after scripts/setup.sh. `cmake --install` puts it in
# <prefix>/${AAGS_PYTHON_INSTALL_DIR} (a site-packages directory).

# /usr/bin/python3 by default: the Debian interpreter that sees python3-numpy and pytest
# (another python3 earlier in PATH would not). pybind11 2.10 reads PYTHON_EXECUTABLE.
if(NOT DEFINED PYTHON_EXECUTABLE)
  if(DEFINED Python_EXECUTABLE)
    set(PYTHON_EXECUTABLE ${Python_EXECUTABLE})
  else()
    set(PYTHON_EXECUTABLE /usr/bin/python3)
  endif()
endif()
set(PYTHON_EXECUTABLE ${PYTHON_EXECUTABLE} CACHE FILEPATH "Python interpreter the aags module is built for")

find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "pybind11 not found (Debian package pybind11-dev): the Python module aags is not built")
  return()
endif()

# A few translation units only: the binding is expensive to compile.
pybind11_add_module(aags_python MODULE NO_EXTRAS
  src/module.cpp
  src/core.cpp
  src/environments.cpp
  src/planners.cpp
  src/planners_env.cpp)
target_link_libraries(aags_python PRIVATE aags::aags)
set_target_properties(aags_python PROPERTIES
  OUTPUT_NAME aags
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# The trivial model of bench_overhead.py as a C++ model (the planners' own cost on it);
# built on request only: cmake --build build --target aags_ring_reference
add_executable(aags_ring_reference EXCLUDE_FROM_ALL ring_reference.cpp)
target_link_libraries(aags_ring_reference PRIVATE aags::aags)
set_target_properties(aags_ring_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The type stub beside the module (IDEs, mypy; help() reads the docstrings).
configure_file(aags.pyi ${CMAKE_CURRENT_BINARY_DIR}/aags.pyi COPYONLY)

execute_process(
  COMMAND ${PYTHON_EXECUTABLE} -c "import sys; print(f'{sys.version_info[0]}.{sys.version_info[1]}')"
  OUTPUT_VARIABLE AAGS_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
set(AAGS_PYTHON_INSTALL_DIR lib/python${AAGS_PYTHON_VERSION}/site-packages
  CACHE STRING "Where `cmake --install` puts the aags module, relative to the prefix")
install(TARGETS aags_python LIBRARY DESTINATION ${AAGS_PYTHON_INSTALL_DIR})
install(FILES aags.pyi DESTINATION ${AAGS_PYTHON_INSTALL_DIR})

# The pytest suite (tests/python), with Debian's pytest, against this build's module and CLI.
if(AAGS_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};AAGS_CLI=$<TARGET_FILE:aags_cli>;AAGS_SOURCE_DIR=${PROJECT_SOURCE_DIR};AAGS_BUILD_DIR=${PROJECT_BINARY_DIR};AAGS_PYTHON_INSTALL_DIR=${AAGS_PYTHON_INSTALL_DIR}"
    TIMEOUT 300)
endif()
