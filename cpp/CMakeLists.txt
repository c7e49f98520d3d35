# The native environments (Gymnasium's classic control set and the swing-up;
# the MuJoCo envs are below).
set(TREEVO_ENV_SOURCES
  src/envs/acrobot.cpp
  src/envs/cartpole.cpp
  src/envs/cartpole_swingup.cpp
  src/envs/mountain_car.cpp
  src/envs/mountain_car_continuous.cpp
  src/envs/pendulum.cpp
  src/envs/registry.cpp)
# They reproduce NumPy's rounding term by term: no fused multiply-adds, which
# compilers may otherwise emit where the target has them (ARM64, -march=native),
# and no SLP vectorisation on GCC, whose vectoriser (GCC 12 at -O2) drops the
# double -> float -> double roundings that mirror NumPy's float32 arithmetic.
set_source_files_properties(${TREEVO_ENV_SOURCES} PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off>;$<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>")

add_library(treevo_core STATIC
  ${TREEVO_ENV_SOURCES}
  src/action_space.cpp
  src/function.cpp
  src/json_text.cpp
  src/policy.cpp
  src/render.cpp
  src/rollout.cpp
  src/spec_reader.cpp
  src/tree.cpp
  src/value.cpp)
add_library(treevo::core ALIAS treevo_core)
target_include_directories(treevo_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(treevo_core PUBLIC cxx_std_20)
# Native population rollouts run on std::thread.
find_package(Threads REQUIRED)
target_link_libraries(treevo_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE $<BUILD_INTERFACE:treevo_warnings>)
# The walker's physics is Box2D's, compiled with Box2D's own options.
if(TREEVO_NATIVE_WALKER)
  target_sources(treevo_core PRIVATE src/envs/bipedal_walker.cpp)
  target_compile_definitions(treevo_core PRIVATE TREEVO_NATIVE_WALKER)
  target_link_libraries(treevo_core PRIVATE treevo_box2d)
endif()
# Gymnasium's MuJoCo v5 envs, compiled against MuJoCo's headers of one release
# (third_party/mujoco) and run on a libmujoco opened at run time, so treevo
# builds, links and installs without MuJoCo (treevo/envs/mujoco.hpp). The model
# files are embedded: each becomes a raw string literal of mujoco_models.inc.
set(_treevo_mujoco_models swimmer hopper half_cheetah walker2d_v5 ant)
set(_treevo_models_inc "")
foreach(model IN LISTS _treevo_mujoco_models)
  set(_file "${CMAKE_CURRENT_SOURCE_DIR}/src/envs/mujoco/${model}.xml")
  file(READ "${_file}" _text)
  string(APPEND _treevo_models_inc "{\"${model}.xml\", R\"treevo_xml(${_text})treevo_xml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_file}")
endforeach()
set(_treevo_generated "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(_treevo_old_inc "")
if(EXISTS "${_treevo_generated}/mujoco_models.inc")
  file(READ "${_treevo_generated}/mujoco_models.inc" _treevo_old_inc)
endif()
if(NOT _treevo_old_inc STREQUAL _treevo_models_inc)  # rewritten only when changed: no needless rebuild
  file(WRITE "${_treevo_generated}/mujoco_models.inc" "${_treevo_models_inc}")
endif()
target_sources(treevo_core PRIVATE src/envs/mujoco_envs.cpp src/envs/mujoco_library.cpp)
# Its rewards are NumPy's to the bit: no fused multiply-adds either.
set_source_files_properties(src/envs/mujoco_envs.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off>")
target_include_directories(treevo_core SYSTEM PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/third_party/mujoco/include")
target_include_directories(treevo_core PRIVATE "${_treevo_generated}")
target_link_libraries(treevo_core PRIVATE ${CMAKE_DL_LIBS})

# Linked into the Python extension module.
set_target_properties(treevo_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
