cmake_minimum_required(VERSION 3.25)
project(treevo VERSION 0.1.0 DESCRIPTION "Growing binary-tree policies for RL control" LANGUAGES CXX)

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
