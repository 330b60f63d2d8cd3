option(FINGERFORGE_BUILD_TESTS "Build the test suite" ON)
option(FINGERFORGE_BUILD_BENCH "Build the benchmarks" ON)
option(FINGERFORGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FINGERFORGE_PYTHON "Build the Python module fingerforge._core (python/, docs/python.md)" OFF)
option(FINGERFORGE_MPI "Cluster runs through MPI when MPI is found (docs/scaling.md)" ON)
option(FINGERFORGE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset, scripts/fuzz)" OFF)

# ccache makes a repeat build of the test command incremental.
find_program(FINGERFORGE_CCACHE ccache)
if(FINGERFORGE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${FINGERFORGE_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FINGERFORGE_CCACHE})
endif()

# Warnings for our own targets only (third-party headers are SYSTEM includes).
add_library(fingerforge_warnings INTERFACE)
target_compile_options(fingerforge_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(FINGERFORGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer (docs/reliability.md "Fuzzing"): every target gets coverage instrumentation and
# ASan + UBSan; only the fuzz executables link the fuzzer itself (-fsanitize=fuzzer, in
# tests/fuzz/CMakeLists.txt).
if(FINGERFORGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FINGERFORGE_FUZZ needs clang for libFuzzer, found ${CMAKE_CXX_COMPILER_ID}: "
                        "use the fuzz preset (cmake --preset fuzz) or -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
