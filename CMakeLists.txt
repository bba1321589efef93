cmake_minimum_required(VERSION 3.25)
project(dribble VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DRIBBLE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRIBBLE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DRIBBLE_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(DRIBBLE_FUZZ "Build the libFuzzer targets (clang only; scripts/fuzz.sh)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(DribbleTargets)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# MPI (Debian's OpenMPI) spreads sweeps and optimisations over ranks
# (docs/parallel.md). Only the dribble executable links it (cli/mpi_session.cpp),
# so the libraries and the installed package do not depend on it. FindMPI's
# C component needs the C language; the C API is all dribble calls.
enable_language(C)
find_package(MPI COMPONENTS C)
option(DRIBBLE_MPI "Build dribble with MPI support (mpirun -np N dribble sweep ...)" ${MPI_C_FOUND})
if(DRIBBLE_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "DRIBBLE_MPI=ON but no MPI was found (Debian: libopenmpi-dev openmpi-bin)")
endif()

if(DRIBBLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The libFuzzer build (scripts/fuzz.sh, docs/fuzzing.md): every target gets
# coverage instrumentation, so the fuzzer sees the parser's branches, and
# ASan + UBSan, so a bad read or undefined behaviour is a crash it keeps.
if(DRIBBLE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DRIBBLE_FUZZ needs clang (CXX=clang++), got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(model)
add_subdirectory(optim)
add_subdirectory(cli)
include(DribblePackage)

# The Python module `dribble` (docs/python.md), built with Debian's pybind11
# against Debian's /usr/bin/python3: pybind11-dev and the module's ABI are
# Debian's, whatever python3 comes first on PATH (a pyenv one, say).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the dribble module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
# Not in the sanitizer and fuzzing builds: an instrumented module loads only
# with the sanitizer runtime preloaded into python3.
if(Python3_FOUND AND pybind11_FOUND AND NOT DRIBBLE_SANITIZE AND NOT DRIBBLE_FUZZ)
  set(dribble_python_default ON)
else()
  set(dribble_python_default OFF)
endif()
option(DRIBBLE_PYTHON "Build the Python module dribble (pybind11)" ${dribble_python_default})
if(DRIBBLE_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "DRIBBLE_PYTHON=ON but Python 3 or pybind11 was not found "
                        "(Debian: python3-dev pybind11-dev python3-pybind11 python3-numpy)")
  endif()
endif()

if(DRIBBLE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

# After tests/: its pytest suite registers with the CTest enabled above.
if(DRIBBLE_PYTHON)
  add_subdirectory(python)
endif()

if(DRIBBLE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()

if(DRIBBLE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
