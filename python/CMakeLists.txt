# The Python package `aags` (docs/PYTHON.md): the pybind11 extension aags._aags, built with
# Debian's pybind11 for /usr/bin/python3, beside the pure-Python modules of python/aags/,
# all in <build>/python/aags/, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import aags"
# works straight after scripts/setup.sh. `cmake --install` puts the package in
# <prefix>/${AAGS_PYTHON_INSTALL_DIR} (a site-packages directory); `pip install .` builds
# it through setup.py, which drives this file.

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
  src/planners_env.cpp
  src/solve.cpp
  src/study_models.cpp
  src/cli.cpp)
target_link_libraries(aags_python PRIVATE aags::aags aags_version aags_cli_commands)
set_target_properties(aags_python PROPERTIES
  OUTPUT_NAME _aags
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/aags
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# The trivial model of bench_overhead.py as a C++ model (the planners' own cost on it);
# built on request only: cmake --build build --target aags_ring_reference
add_executable(aags_ring_reference EXCLUDE_FROM_ALL ring_reference.cpp)
target_link_libraries(aags_ring_reference PRIVATE aags::aags)
set_target_properties(aags_ring_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# The pure-Python modules and the type stub (IDEs, mypy; help() reads the docstrings) beside
# the extension: <build>/python/aags/ is the package as installed.
file(GLOB AAGS_PYTHON_PACKAGE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aags/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/aags/py.typed)
foreach(file IN LISTS AAGS_PYTHON_PACKAGE_FILES)
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/aags/${name} COPYONLY)
endforeach()
configure_file(aags.pyi ${CMAKE_CURRENT_BINARY_DIR}/aags/__init__.pyi COPYONLY)

execute_process(
  COMMAND ${PYTHON_EXECUTABLE} -c "import sys; print(f'{sys.version_info[0]}.{sys.version_info[1]}')"
  OUTPUT_VARIABLE AAGS_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
set(AAGS_PYTHON_INSTALL_DIR lib/python${AAGS_PYTHON_VERSION}/site-packages
  CACHE STRING "Where `cmake --install` puts the aags module, relative to the prefix")
# build/aags hands a study of a Python model to this package (apps/main.cpp).
target_compile_definitions(aags_cli PRIVATE
  AAGS_PYTHON_EXECUTABLE="${PYTHON_EXECUTABLE}"
  AAGS_BUILD_DIR="${PROJECT_BINARY_DIR}"
  AAGS_PYTHON_INSTALLED_PACKAGE_DIR="${CMAKE_INSTALL_PREFIX}/${AAGS_PYTHON_INSTALL_DIR}")
install(TARGETS aags_python LIBRARY DESTINATION ${AAGS_PYTHON_INSTALL_DIR}/aags)
install(FILES ${AAGS_PYTHON_PACKAGE_FILES} DESTINATION ${AAGS_PYTHON_INSTALL_DIR}/aags)
install(FILES aags.pyi DESTINATION ${AAGS_PYTHON_INSTALL_DIR}/aags RENAME __init__.pyi)

# The pytest suite (tests/python), with Debian's pytest, against this build's module and CLI.
if(AAGS_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};AAGS_CLI=$<TARGET_FILE:aags_cli>;AAGS_SOURCE_DIR=${PROJECT_SOURCE_DIR};AAGS_BUILD_DIR=${PROJECT_BINARY_DIR};AAGS_PYTHON_INSTALL_DIR=${AAGS_PYTHON_INSTALL_DIR}"
    TIMEOUT 300)
  # `pip install` into a fresh virtual environment, then the same suite against the installed
  # package (tests/python_package_test.py); reuses this build's compiled extension.
  add_test(NAME python.package
    COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python_package_test.py
            --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR} --cli $<TARGET_FILE:aags_cli>)
  set_tests_properties(python.package PROPERTIES TIMEOUT 600)
endif()
