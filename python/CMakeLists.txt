# python/: the Python module `dribble` (docs/python.md). An edge layer like
# cli/: it links dribble_cli_lib for the study reader and the commands it
# wraps (optimize, export), and model/ and optim/ for the rest.

# The module is a shared object, so everything linked into it must be
# position-independent. The libraries are static; -fPIC alone would stop
# GCC from inlining their exported functions into each other (semantic
# interposition), which the static executable never needs, so
# -fno-semantic-interposition keeps their code as it was.
foreach(lib dribble_core dribble_physics dribble_system dribble_simulation dribble_control
            dribble_analysis dribble_optim dribble_cli_lib)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

pybind11_add_module(dribble_python
  module.cpp
  py_json.cpp
  py_study.cpp
  py_simulate.cpp
  py_orbit.cpp
  py_optimize.cpp)
target_include_directories(dribble_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dribble_python PRIVATE dribble_cli_lib)
dribble_warnings(dribble_python)
# `import dribble` finds build/python/dribble.cpython-*.so (PYTHONPATH=build/python).
set_target_properties(dribble_python PROPERTIES
  OUTPUT_NAME dribble
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")

# Debian's python3 reads lib/python3.X/dist-packages under both /usr/local
# (the default prefix) and /usr, so that is where the module goes, relative
# to the prefix (`cmake --install --prefix P` puts it under P).
set(DRIBBLE_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where the dribble Python module is installed (relative to the prefix)")
install(TARGETS dribble_python LIBRARY DESTINATION "${DRIBBLE_PYTHON_INSTALL_DIR}")

if(DRIBBLE_BUILD_TESTS)
  # The suite runs the built CLI to compare with it (same code, same numbers).
  add_test(NAME python_pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES
    LABELS python
    TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};DRIBBLE_EXE=$<TARGET_FILE:dribble>;DRIBBLE_SOURCE_DIR=${PROJECT_SOURCE_DIR};TMPDIR=${DRIBBLE_TEST_TMPDIR}")
endif()
