# libFuzzer harnesses (docs/HARDENING.md), configured by -DAAGS_FUZZ=ON with clang (the
# library and every other target are then built with -fsanitize=fuzzer-no-link plus ASan and
# UBSan, see the top-level CMakeLists.txt). One program per fuzz/<name>_fuzz.cpp, written to
# <build>/fuzz/<name>_fuzz, with its seed corpus in fuzz/corpus/<name>_fuzz/.
#
# ctest gets two tests per harness:
#   fuzz.<name>.corpus   replays every committed corpus file once (-runs=0);
#   fuzz.<name>.bounded  fuzzes AAGS_FUZZ_RUNS inputs with a fixed seed (a count, not a time,
#                        so that the run is the same on every machine), starting from the
#                        committed corpus; new inputs go to <build>/fuzz/work/<name>/ (emptied
#                        first), never into the source tree, a crash to <build>/fuzz/artifacts/.
# Long campaigns: scripts/fuzz.sh [seconds].

set(AAGS_FUZZ_RUNS 1000 CACHE STRING "Inputs each harness fuzzes in its bounded ctest run")

file(GLOB AAGS_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${AAGS_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE aags::aags)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(work ${CMAKE_BINARY_DIR}/fuzz/work/${name})
  set(artifacts ${CMAKE_BINARY_DIR}/fuzz/artifacts)
  add_test(NAME fuzz.${name}.corpus COMMAND ${name} -runs=0 ${corpus})
  add_test(NAME fuzz.${name}.bounded
    COMMAND sh -c "rm -rf '${work}' && mkdir -p '${work}' '${artifacts}' && exec '$<TARGET_FILE:${name}>' \
-seed=1 -runs=${AAGS_FUZZ_RUNS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
-artifact_prefix='${artifacts}/${name}-' '${work}' '${corpus}'")
  set_tests_properties(fuzz.${name}.corpus fuzz.${name}.bounded PROPERTIES LABELS fuzz)
  set_tests_properties(fuzz.${name}.bounded PROPERTIES TIMEOUT 300)
endforeach()
