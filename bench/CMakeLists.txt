# Google Benchmark suites, one executable per module (bench/<module>_bench.cpp).
file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(_src ${_bench_srcs})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE fingerforge::fingerforge benchmark::benchmark fingerforge_warnings)
endforeach()

# Embree is only measured against (bench/contact_bench.cpp), not used by the library.
find_package(embree 3 QUIET)
if(TARGET contact_bench AND embree_FOUND)
  target_link_libraries(contact_bench PRIVATE embree)
  target_compile_definitions(contact_bench PRIVATE FINGERFORGE_HAVE_EMBREE=1)
endif()
