# cmake -P: the installed-package test (tests/install/CMakeLists.txt). Fails with a message
# naming the step and what it printed.
function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${out}\n${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
endfunction()

# A value printed as "<key> <number>" must be within tol of want.
function(expect_value text key want tol)
  if(NOT text MATCHES "(^|\n)${key} ([^\n]+)")
    message(FATAL_ERROR "no '${key}' line in:\n${text}")
  endif()
  set(got "${CMAKE_MATCH_2}")
  string(REGEX MATCH "^[-+0-9.eE]+$" _num "${got}")
  if(NOT _num)
    message(FATAL_ERROR "${key}: '${got}' is not a number")
  endif()
  # |got − want| ≤ tol without floating-point math in CMake: let the shell's awk decide.
  execute_process(COMMAND awk "BEGIN { d = ${got} - (${want}); if (d < 0) d = -d; exit !(d <= ${tol}) }"
                  RESULT_VARIABLE within)
  if(NOT within EQUAL 0)
    message(FATAL_ERROR "${key}: ${got}, expected ${want} ± ${tol}")
  endif()
  message(STATUS "${key} ${got} (expected ${want} ± ${tol})")
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# What was installed: the package config, the headers, no private header.
foreach(f lib/cmake/fingerforge/fingerforgeConfig.cmake lib/cmake/fingerforge/fingerforgeConfigVersion.cmake
          lib/cmake/fingerforge/fingerforgeTargets.cmake include/fingerforge/core/version.hpp
          include/fingerforge/pipeline/pipeline.hpp bin/fingerforge)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
file(GLOB_RECURSE headers RELATIVE ${prefix}/include ${prefix}/include/*)
list(SORT headers)
list(LENGTH headers n_headers)
if(n_headers LESS 40)
  message(FATAL_ERROR "only ${n_headers} headers installed: ${headers}")
endif()
set(all "// Every installed public header, in one translation unit, without src/.\n")
foreach(h IN LISTS headers)
  if(NOT h MATCHES "^fingerforge/.*\\.hpp$")
    message(FATAL_ERROR "installed a file that is not a public header: include/${h}")
  endif()
  string(APPEND all "#include \"${h}\"\n")
endforeach()
file(WRITE ${WORK_DIR}/all_headers.cpp "${all}")
message(STATUS "${n_headers} public headers in one translation unit")

set(build ${WORK_DIR}/build)
set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configure examples/cpp" ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${build} -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX} "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" ${launcher}
    -DFINGERFORGE_CONSUMER_EXTRA_SOURCES=${WORK_DIR}/all_headers.cpp)
run("build examples/cpp" ${CMAKE_COMMAND} --build ${build})

# The paper's Table 1 object 2 (docs/quality.md): Q_fc = Q_com = Q_v = 1, ε = 0.32688675148234.
run("score_grasp" ${build}/score_grasp)
message(STATUS "score_grasp:\n${OUT}")
expect_value("${OUT}" rank 6 0)
expect_value("${OUT}" force_closure 1 0)
expect_value("${OUT}" q_fc 1 1e-9)
expect_value("${OUT}" q_com 1 1e-9)
expect_value("${OUT}" q_v 1 1e-9)
expect_value("${OUT}" epsilon 0.32688675148234 1e-9)

# A 20 × 30 × 10 mm box as ASCII STL (12 outward triangles): volume 6000 mm³.
set(stl "solid box\n")
function(tri a b c)
  string(APPEND stl "facet normal 0 0 0\nouter loop\nvertex ${a}\nvertex ${b}\nvertex ${c}\nendloop\nendfacet\n")
  set(stl "${stl}" PARENT_SCOPE)
endfunction()
set(p000 "0 0 0")
set(p100 "20 0 0")
set(p010 "0 30 0")
set(p110 "20 30 0")
set(p001 "0 0 10")
set(p101 "20 0 10")
set(p011 "0 30 10")
set(p111 "20 30 10")
foreach(t "p000 p010 p110" "p000 p110 p100"    # bottom, −z
          "p001 p101 p111" "p001 p111 p011"    # top, +z
          "p000 p100 p101" "p000 p101 p001"    # −y
          "p010 p011 p111" "p010 p111 p110"    # +y
          "p000 p001 p011" "p000 p011 p010"    # −x
          "p100 p110 p111" "p100 p111 p101")   # +x
  separate_arguments(v UNIX_COMMAND "${t}")
  list(GET v 0 a)
  list(GET v 1 b)
  list(GET v 2 c)
  tri("${${a}}" "${${b}}" "${${c}}")
endforeach()
string(APPEND stl "endsolid box\n")
file(WRITE ${WORK_DIR}/box.stl "${stl}")
run("part_summary" ${build}/part_summary ${WORK_DIR}/box.stl)
message(STATUS "part_summary:\n${OUT}")
expect_value("${OUT}" volume_mm3 6000 1e-6)
expect_value("${OUT}" triangles 12 0)
if(NOT OUT MATCHES "extents_mm 20.000000 30.000000 10.000000")
  message(FATAL_ERROR "part_summary: wrong extents in:\n${OUT}")
endif()
# A bad file: the library's InputError, naming the file, and exit status 2.
file(WRITE ${WORK_DIR}/bad.stl "solid nothing\nendsolid nothing\n")
execute_process(COMMAND ${build}/part_summary ${WORK_DIR}/bad.stl RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "bad\\.stl")
  message(FATAL_ERROR "part_summary on an empty STL: exit ${rc}, stderr '${err}' (expected 2 and the file named)")
endif()
# A design job through the library (design_job) and through the installed CLI: the same summary.
file(WRITE ${WORK_DIR}/job.yaml "grasp_space:\n  depth: 5\n  theta: {from: 0.0, to: 3.0, step: 0.5}\n"
     "  y_o: {from: -4, to: 4, step: 2}\nfinger:\n  d_f: [7, 11, 15]\nparts:\n  - {name: box, file: box.stl, mass: 20}\n")
run("design_job" ${build}/design_job ${WORK_DIR}/job.yaml ${WORK_DIR}/lib-out)
set(lib_summary "${OUT}")
message(STATUS "design_job:\n${lib_summary}")
expect_value("${lib_summary}" computed_rows 105 0)
string(REGEX REPLACE "computed_rows [0-9]+\n$" "" lib_summary "${lib_summary}")
if(NOT lib_summary MATCHES "^chosen design: d_f = [0-9]+ mm, fingertip score FS = 0\\.[0-9]+ \\(1 part, 3 designs, 35 poses each\\)")
  message(FATAL_ERROR "design_job: no chosen design in:\n${lib_summary}")
endif()
run("installed fingerforge design" ${prefix}/bin/fingerforge design ${WORK_DIR}/job.yaml --out ${WORK_DIR}/cli-out
    --no-report --no-fingers)
string(FIND "${OUT}" "${lib_summary}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the library's summary\n${lib_summary}\nis not the CLI's:\n${OUT}")
endif()
foreach(table fingertip_scores.csv chosen_grasps.csv feasible_counts.csv best_worst.csv)
  file(READ ${WORK_DIR}/lib-out/${table} lib_table)
  file(READ ${WORK_DIR}/cli-out/${table} cli_table)
  if(NOT lib_table STREQUAL cli_table)
    message(FATAL_ERROR "${table} differs between design_job and fingerforge design")
  endif()
endforeach()

run("installed fingerforge --version" ${prefix}/bin/fingerforge --version)
message(STATUS "installed CLI: ${OUT}")
