cmake_minimum_required(VERSION 3.25)
project(fingerforge VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Three-contact fingertip design and grasp planning for parallel-jaw grippers")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(FingerforgeOptions)
include(FingerforgeDependencies)

# Version and git revision, recorded with every result (provenance).
include(FingerforgeVersion)

add_subdirectory(src)
add_subdirectory(apps/fingerforge)
# cmake --install: the CLI, the headers, the libraries and find_package(fingerforge) (docs/cpp.md).
include(FingerforgeInstall)
if(FINGERFORGE_PYTHON)
  add_subdirectory(python)   # the pybind11 module; setup.py builds it (docs/python.md)
endif()

if(FINGERFORGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)   # with tests/fuzz: the fuzz targets and their replay test
elseif(FINGERFORGE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(FINGERFORGE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
