find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per file: tests/<module>_test.cpp tests src/<module>.cpp.
file(GLOB AAGS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${AAGS_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE aags::aags GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    AAGS_CLI_PATH="$<TARGET_FILE:aags_cli>"
    AAGS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} aags_cli)
  # (sanitizer builds list the tests more slowly)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endforeach()

# The installed package builds a consumer project through find_package(aags); not in the
# sanitizer build (it checks packaging, not memory safety, and the consumer is not sanitized).
if(NOT AAGS_SANITIZE)
  add_test(NAME install.find_package
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.find_package PROPERTIES TIMEOUT 300)
endif()

# `aags submit` on a real single-node Slurm cluster (munged, slurmctld, slurmd started by the
# test as root; skipped with exit 77 where it cannot run). Not in the sanitizer build: the
# cluster only runs the CLI, whose submit paths the sanitized submit_cli_test covers.
if(NOT AAGS_SANITIZE)
  add_test(NAME slurm.cluster
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:aags_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm.cluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400 PROCESSORS 2)
endif()
# The decision-graph inspector in headless Chromium (tests/browser; docs/INSPECT.md): skipped
# (exit 77) where chromium, chromium-driver or python3-selenium is missing. Not in the
# sanitizer build (it checks the page, which the Release build renders the same).
if(NOT AAGS_SANITIZE)
  add_test(NAME inspect.browser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/inspector_browser_test.py
            --cli $<TARGET_FILE:aags_cli> --out ${PROJECT_BINARY_DIR}/inspect)
  set_tests_properties(inspect.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
