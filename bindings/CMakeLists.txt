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
