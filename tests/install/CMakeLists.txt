# find_package(fingerforge) from an installed tree (issue 18 §2, docs/cpp.md): install this
# build into a scratch prefix, build examples/cpp against it with every public header in one
# translation unit (no src/ on its include path), and run its programs.
set(_work ${CMAKE_CURRENT_BINARY_DIR}/consumer)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _type)
set(_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_type}}")
if(FINGERFORGE_SANITIZE)
  # The installed libraries are instrumented: their user must link the sanitizers' runtimes.
  string(APPEND _flags " -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
endif()
add_test(NAME Install.ConsumerBuildsAgainstTheInstalledPackage
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/cpp
                 -DWORK_DIR=${_work}
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -DCXX_FLAGS=${_flags}
                 -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
# It compiles and links a project of its own: start it first.
set_tests_properties(Install.ConsumerBuildsAgainstTheInstalledPackage PROPERTIES COST 2000 TIMEOUT 900)
