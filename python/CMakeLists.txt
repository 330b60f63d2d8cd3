# The Python module fingerforge._core (issue 18 §1, docs/python.md): a thin pybind11 layer over
# the library; the Pythonic API is python/fingerforge/__init__.py. setup.py configures the
# project with FINGERFORGE_PYTHON=ON, builds this one target and copies it into the package.
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)  # after Python: pybind11 then uses FindPython's interpreter
find_package(TBB REQUIRED)

# NO_EXTRAS: no link-time optimisation (it made every link after a change take a minute; the
# work is in the static libraries, which are optimised as they are) and no stripping.
pybind11_add_module(fingerforge_python MODULE NO_EXTRAS
  src/module.cpp
  src/part.cpp
  src/quality.cpp
  src/design.cpp)
set_target_properties(fingerforge_python PROPERTIES OUTPUT_NAME _core)
target_link_libraries(fingerforge_python PRIVATE fingerforge::fingerforge TBB::tbb nlohmann_json::nlohmann_json
                                                 fingerforge_warnings)
fingerforge_have_definitions(fingerforge_python)
