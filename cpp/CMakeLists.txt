add_library(treevo_core STATIC
  src/action_space.cpp
  src/function.cpp
  src/policy.cpp
  src/render.cpp
  src/spec_reader.cpp
  src/tree.cpp
  src/value.cpp)
add_library(treevo::core ALIAS treevo_core)
target_include_directories(treevo_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(treevo_core PUBLIC cxx_std_20)
target_link_libraries(treevo_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:treevo_warnings>)
# Linked into the Python extension module.
set_target_properties(treevo_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
