# mpirun -n N fingerforge design (issue 19, docs/scaling.md): the same results on 1, 2 and 3
# ranks, with an optimiser too, and a killed rank that stops the run and a rerun that finishes;
# validate and design --verify/--validate the same on ranks, and a killed rank during the trials.
find_program(FINGERFORGE_MPIRUN NAMES mpirun mpiexec)
if(NOT FINGERFORGE_MPIRUN)
  message(STATUS "mpirun not found: the cluster tests are left out (Debian's openmpi-bin)")
  return()
endif()
fingerforge_test_module(cluster FIRST "ClusterRun.*" fingerforge_cluster fingerforge_store nlohmann_json::nlohmann_json SQLite::SQLite3)
target_compile_definitions(cluster_tests PRIVATE FINGERFORGE_MPIRUN="${FINGERFORGE_MPIRUN}")
fingerforge_have_definitions(cluster_tests)
