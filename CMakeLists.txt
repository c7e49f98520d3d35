cmake_minimum_required(VERSION 3.25)
# The version is written once, in pyproject.toml: scikit-build-core hands it
# over as SKBUILD_PROJECT_VERSION; a plain CMake build reads the file (its
# numeric release part, the form project() takes).
if(DEFINED SKBUILD_PROJECT_VERSION)
  set(TREEVO_PROJECT_VERSION "${SKBUILD_PROJECT_VERSION}")
else()
  file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml" TREEVO_PROJECT_VERSION
       REGEX "^version = \"[0-9]+(\\.[0-9]+)*" LIMIT_COUNT 1)
  string(REGEX MATCH "[0-9]+(\\.[0-9]+)*" TREEVO_PROJECT_VERSION "${TREEVO_PROJECT_VERSION}")
  if(NOT TREEVO_PROJECT_VERSION)
    message(FATAL_ERROR "treevo: no `version = \"...\"` line in pyproject.toml")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml")
endif()
project(treevo VERSION ${TREEVO_PROJECT_VERSION} DESCRIPTION "Growing binary-tree policies for RL control" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and tools are for developers of treevo itself, not for projects that
# embed it, and never for wheels (pyproject.toml turns them off).
option(TREEVO_BUILD_TESTS "Build the GoogleTest units and register pytest with ctest" ${PROJECT_IS_TOP_LEVEL})
option(TREEVO_BUILD_TOOLS "Build the treevo-eval policy evaluator" ${PROJECT_IS_TOP_LEVEL})
option(TREEVO_BUILD_PYTHON "Build the treevo._core Python module" ${SKBUILD})

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)

add_subdirectory(cpp)
if(TREEVO_BUILD_TOOLS)
  add_subdirectory(cpp/tools)
endif()
if(TREEVO_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(TREEVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
