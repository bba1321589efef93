# Installation and the CMake package `dribble` (docs/library.md).
#
# `cmake --install <build> --prefix P` lays out
#   P/lib/libdribble_{core,physics,system,simulation,control,analysis,optim,cli_lib}.a
#   P/include/dribble/{model/<layer>,optim,cli}/*.h  (so that
#       `#include "model/simulation/simulator.h"` reads as in the source tree)
#   P/bin/dribble
#   P/share/dribble/studies/   the shipped studies, their CSV and the schema
#   P/lib/cmake/dribble/       dribbleConfig.cmake, its version file, targets
# and `find_package(dribble CONFIG REQUIRED)` gives dribble::model,
# dribble::optim and dribble::cli.
#
# Included from the top-level CMakeLists.txt after model/, optim/ and cli/, so
# their source lists stay untouched here: only install and export rules.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(DRIBBLE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/dribble"
    CACHE STRING "Where dribbleConfig.cmake is installed (relative to the prefix)")

# Consumers spell the targets dribble::model etc.; the same names as aliases
# let a project that adds this tree with add_subdirectory() use them too.
set_target_properties(dribble_model PROPERTIES EXPORT_NAME model)
set_target_properties(dribble_optim PROPERTIES EXPORT_NAME optim)
set_target_properties(dribble_cli_lib PROPERTIES EXPORT_NAME cli)
add_library(dribble::model ALIAS dribble_model)
add_library(dribble::optim ALIAS dribble_optim)
add_library(dribble::cli ALIAS dribble_cli_lib)

install(TARGETS dribble_core dribble_physics dribble_system dribble_simulation dribble_control
  dribble_analysis dribble_model dribble_optim dribble_cli_lib
  EXPORT dribbleTargets
  ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(TARGETS dribble RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# Headers are globbed when installing, not when configuring: a header added
# to model/control/ (or anywhere under model/) is installed without a
# re-configure, and a folder that does not exist yet is simply skipped.
# include/dribble is the INSTALL_INTERFACE include directory of the targets.
# Only the public headers: cmake/internal_headers.txt lists the others.
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/internal_headers.txt" dribble_internal_headers
  REGEX "^[a-z]")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_LIST_DIR}/internal_headers.txt")
foreach(dir model optim cli)
  set(excluded)
  foreach(header IN LISTS dribble_internal_headers)
    if(header MATCHES "^${dir}/")
      string(REPLACE "." "\\." pattern "${header}")
      list(APPEND excluded REGEX "/${pattern}$" EXCLUDE)
    endif()
  endforeach()
  # cli/plot/ holds the plot scripts (installed to share/dribble), no header.
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/${dir}/"
    DESTINATION "include/dribble/${dir}"
    FILES_MATCHING PATTERN "*.h" ${excluded} PATTERN "plot" EXCLUDE)
endforeach()

# The studies refer to their schema ("$schema": "study.schema.json") and CSV
# trajectories by relative paths, so they stay in one folder.
set(DRIBBLE_STUDIES_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/dribble/studies")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/studies/"
  DESTINATION "${DRIBBLE_STUDIES_INSTALL_DIR}"
  FILES_MATCHING PATTERN "*.json" PATTERN "*.csv")

install(EXPORT dribbleTargets
  NAMESPACE dribble::
  DESTINATION "${DRIBBLE_INSTALL_CMAKEDIR}")

configure_package_config_file(
  "${CMAKE_CURRENT_LIST_DIR}/dribbleConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/dribbleConfig.cmake"
  INSTALL_DESTINATION "${DRIBBLE_INSTALL_CMAKEDIR}"
  PATH_VARS DRIBBLE_STUDIES_INSTALL_DIR)
# 0.x: a minor version may change the interface, so only the same minor
# version is accepted.
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/dribbleConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/dribbleConfig.cmake"
  "${PROJECT_BINARY_DIR}/dribbleConfigVersion.cmake"
  DESTINATION "${DRIBBLE_INSTALL_CMAKEDIR}")
