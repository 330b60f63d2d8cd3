# Every dependency is a Debian 12 package (see docs/dependencies.md and
# scripts/install-deps.sh). No download steps.
find_package(Eigen3 3.4 CONFIG REQUIRED)   # CONFIG: CGAL ships a FindEigen3 without a target
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
# lib3MF's .pc lists -lzip, whose -dev package Debian's lib3mf-dev does not pull in; the
# shared library carries its own dependencies, so link it directly.
pkg_check_modules(LIB3MF_PC REQUIRED lib3MF)
find_library(LIB3MF_LIBRARY NAMES 3MF HINTS ${LIB3MF_PC_LIBRARY_DIRS} REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
# Cairo draws the finger previews (OpenCASCADE renders only through GLX, no headless PNG).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Qhull REQUIRED)
find_package(TBB REQUIRED)
find_package(SQLite3 REQUIRED)
# The design optimiser (issue 17 §3). Debian's libnlopt-dev ships a second NLoptConfig.cmake
# (cmake/nlopt, the C library alone); the C++ one is under cmake/nlopt_cxx.
find_package(NLopt CONFIG REQUIRED HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
if(NOT TARGET NLopt::nlopt_cxx)
  message(FATAL_ERROR "NLopt's C++ library (Debian's libnlopt-cxx-dev) was not found: found ${NLopt_DIR}")
endif()

find_package(OpenCASCADE QUIET)
if(OpenCASCADE_FOUND)
  set(FINGERFORGE_HAVE_OCCT ON)
  message(STATUS "OpenCASCADE ${OpenCASCADE_VERSION}: STEP/IGES import and CAD export enabled")
else()
  set(FINGERFORGE_HAVE_OCCT OFF)
  message(WARNING "OpenCASCADE not found: STEP/IGES import and demo part generation are disabled")
endif()

# Physics validation (issue 8, docs/validation.md): MuJoCo 2.2 for the simulation and CGAL 5.5
# (header-only) for the convex pieces of the part's collision geometry. Optional like
# OpenCASCADE: without them the sim module and `fingerforge validate` are left out.
find_package(mujoco QUIET)
find_package(CGAL QUIET)
if(mujoco_FOUND AND CGAL_FOUND)
  set(FINGERFORGE_HAVE_SIM ON)
  message(STATUS "MuJoCo ${mujoco_VERSION} and CGAL ${CGAL_VERSION}: physics validation enabled")
else()
  set(FINGERFORGE_HAVE_SIM OFF)
  message(WARNING "MuJoCo (libmujoco-dev) or CGAL (libcgal-dev) not found: physics validation is disabled")
endif()

# Cluster runs (issue 19, docs/scaling.md): Open MPI's C API (Debian's libopenmpi-dev), optional;
# without it fingerforge is the single-process tool it always was.
# The C API from C++ (MPI::MPI_CXX without the deprecated C++ bindings, so that a C++-only project
# finds it too: the installed package's config does the same).
if(FINGERFORGE_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(FINGERFORGE_MPI AND MPI_CXX_FOUND)
  set(FINGERFORGE_HAVE_MPI ON)
  message(STATUS "MPI ${MPI_CXX_VERSION}: cluster runs enabled (mpirun -n N fingerforge design)")
else()
  set(FINGERFORGE_HAVE_MPI OFF)
  if(FINGERFORGE_MPI)
    message(STATUS "MPI (libopenmpi-dev) not found: cluster runs are disabled")
  endif()
endif()

# The optional backends found above as compile definitions of `target`, for its sources'
# #ifdef FINGERFORGE_HAVE_OCCT / FINGERFORGE_HAVE_SIM / FINGERFORGE_HAVE_MPI: their names and
# conditions in one place.
function(fingerforge_have_definitions target)
  foreach(_backend OCCT SIM MPI)
    if(FINGERFORGE_HAVE_${_backend})
      target_compile_definitions(${target} PRIVATE FINGERFORGE_HAVE_${_backend}=1)
    endif()
  endforeach()
endfunction()

if(FINGERFORGE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(FINGERFORGE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
