find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.12 CONFIG REQUIRED)

pybind11_add_module(_core MODULE
  module.cpp
  action_space.cpp
  envs.cpp
  episode.cpp
  policy.cpp
  rollout.cpp
  tree.cpp)
target_link_libraries(_core PRIVATE treevo::core treevo_warnings)
# scikit-build-core places this relative to the wheel's platlib.
install(TARGETS _core LIBRARY DESTINATION treevo)

# The commit a wheel is built from, for the provenance line of a run's config.toml
# (an installed package is not a checkout, so it cannot ask git at run time).
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE TREEVO_COMMIT
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/_build_commit.txt" "${TREEVO_COMMIT}\n")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/_build_commit.txt" DESTINATION treevo)
