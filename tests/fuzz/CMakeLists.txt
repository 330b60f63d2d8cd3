# Fuzzing (docs/reliability.md "Fuzzing"). Every tests/fuzz/<target>_fuzz.cpp defines
# LLVMFuzzerTestOneInput; its seeds are made at build time into
# <build>/tests/fuzz/corpus/<target>/ (the target fuzz_corpus), its findings are
# regressions/<target>/ in the source tree.
# - FINGERFORGE_FUZZ=ON (clang, the fuzz preset): one libFuzzer executable per target in
#   <build>/fuzzers/, all built by the target `fuzzers`; scripts/fuzz runs them.
# - FINGERFORGE_BUILD_TESTS=ON: fuzz_tests replays every seed and regression through the same
#   sources in the normal build (replay_test.cpp).
set(_fuzz_targets stl obj ply off job quality)
set(_fuzz_links_stl fingerforge_part)
set(_fuzz_links_obj fingerforge_part)
set(_fuzz_links_ply fingerforge_part)
set(_fuzz_links_off fingerforge_part)
set(_fuzz_links_job fingerforge_design)
set(_fuzz_links_quality fingerforge_grasp)

# The seed corpus: make_corpus.py writes it anew when it changes or when the job defaults do
# (their text is a job seed, printed by fuzz_job_defaults from the library).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
set(_job_defaults ${CMAKE_CURRENT_BINARY_DIR}/job_defaults.yaml)
add_executable(fuzz_job_defaults job_defaults.cpp)
target_link_libraries(fuzz_job_defaults PRIVATE fingerforge_design fingerforge_warnings)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/corpus.stamp
  COMMAND fuzz_job_defaults ${_job_defaults}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.py --out ${_corpus}
          --job-defaults ${_job_defaults}
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/corpus.stamp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.py fuzz_job_defaults
  COMMENT "Writing the fuzz seed corpus into ${_corpus}"
  VERBATIM)
add_custom_target(fuzz_corpus DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/corpus.stamp)

if(FINGERFORGE_FUZZ)
  add_custom_target(fuzzers)
  add_dependencies(fuzzers fuzz_corpus)
  foreach(_t IN LISTS _fuzz_targets)
    add_executable(${_t}_fuzz ${_t}_fuzz.cpp)
    target_link_libraries(${_t}_fuzz PRIVATE ${_fuzz_links_${_t}} fingerforge_warnings)
    target_compile_options(${_t}_fuzz PRIVATE -fsanitize=fuzzer)
    target_link_options(${_t}_fuzz PRIVATE -fsanitize=fuzzer)
    set_target_properties(${_t}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzzers)
    add_dependencies(fuzzers ${_t}_fuzz)
  endforeach()
endif()

if(FINGERFORGE_BUILD_TESTS)
  set(_replay_srcs replay_test.cpp)
  foreach(_t IN LISTS _fuzz_targets)
    # One wrapper per target renames its entry point (a per-source definition would leak into
    # the libFuzzer executable when both are configured).
    set(_w ${CMAKE_CURRENT_BINARY_DIR}/replay_${_t}.cpp)
    file(CONFIGURE OUTPUT ${_w} CONTENT
         "#define FINGERFORGE_FUZZ_ENTRY fingerforge_fuzz_${_t}\n#include \"${CMAKE_CURRENT_SOURCE_DIR}/${_t}_fuzz.cpp\"\n")
    list(APPEND _replay_srcs ${_w})
    list(APPEND _replay_links ${_fuzz_links_${_t}})
  endforeach()
  list(REMOVE_DUPLICATES _replay_links)
  add_executable(fuzz_tests ${_replay_srcs})
  target_include_directories(fuzz_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_tests PRIVATE FINGERFORGE_FUZZ_REPLAY=1
                             FINGERFORGE_FUZZ_CORPUS_DIR="${_corpus}"
                             FINGERFORGE_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/regressions")
  target_link_libraries(fuzz_tests PRIVATE ${_replay_links} fingerforge_test_support GTest::gtest_main
                                           fingerforge_warnings)
  add_dependencies(fuzz_tests fuzz_corpus)
  gtest_discover_tests(fuzz_tests DISCOVERY_TIMEOUT 60)
endif()
