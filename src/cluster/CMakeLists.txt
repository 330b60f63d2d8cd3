# Cluster runs (issue 19, docs/scaling.md): the design search's tasks and, with the sim module,
# the physics' trials across MPI ranks.
fingerforge_module(cluster cluster.cpp)
target_link_libraries(fingerforge_cluster PUBLIC fingerforge_design fingerforge_store fingerforge_core
                      PRIVATE MPI::MPI_CXX TBB::tbb)
if(FINGERFORGE_HAVE_SIM)
  target_sources(fingerforge_cluster PRIVATE trials.cpp)
  target_link_libraries(fingerforge_cluster PUBLIC fingerforge_sim)
endif()
fingerforge_have_definitions(fingerforge_cluster)
# The C API only: mpi.h in C++ would pull in the deprecated C++ bindings (libmpi_cxx).
target_compile_definitions(fingerforge_cluster PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
