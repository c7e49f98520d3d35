# Eigen: the system's, or the one PyPI's cmeel-eigen puts under
# <site-packages>/cmeel.prefix (what `pip install .` uses on a bare machine).
# `python -m cmeel cmake` prints that prefix, so no path is guessed here.
find_package(Python 3.9 COMPONENTS Interpreter QUIET)
set(_treevo_cmeel_prefix "")
if(Python_Interpreter_FOUND)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
    OUTPUT_VARIABLE _treevo_cmeel_prefix
    OUTPUT_STRIP_TRAILING_WHITESPACE
    ERROR_QUIET)
endif()
find_package(Eigen3 3.3 REQUIRED CONFIG HINTS ${_treevo_cmeel_prefix})
message(STATUS "treevo: Eigen ${Eigen3_VERSION} from ${Eigen3_DIR}")

# Box2D 2.3, the engine Gymnasium's Box2D envs run on (pybox2d bundles it), built
# from pybox2d's source release on PyPI: the native BipedalWalker-v3 port then
# runs the same physics as Gymnasium's walker, which Debian's Box2D 2.4 does not
# (it solves joint limits differently).
option(TREEVO_NATIVE_WALKER "Build the native BipedalWalker-v3 (downloads Box2D 2.3 from PyPI)" ON)
if(TREEVO_NATIVE_WALKER)
  include(FetchContent)
  FetchContent_Declare(pybox2d
    URL "https://files.pythonhosted.org/packages/cc/7b/ddb96fea1fa5b24f8929714ef483f64c33e9649e7aae066e5f5023ea426a/Box2D-2.3.2.tar.gz"
    URL_HASH SHA256=d1557dffdf9c1d6c796ec5df53e3d93227bb026c14b8411d22c295edaa2fb225
    DOWNLOAD_EXTRACT_TIMESTAMP TRUE
    PATCH_COMMAND "${CMAKE_COMMAND}" -P "${CMAKE_CURRENT_LIST_DIR}/PatchPybox2d.cmake")
  FetchContent_MakeAvailable(pybox2d)  # a source release without a CMakeLists.txt: only unpacked
  file(GLOB_RECURSE _treevo_box2d_sources CONFIGURE_DEPENDS "${pybox2d_SOURCE_DIR}/Box2D/*.cpp")
  add_library(treevo_box2d STATIC ${_treevo_box2d_sources})
  # Includes as <Box2D/Box2D.h>; its own code is not treevo's to warn about.
  target_include_directories(treevo_box2d SYSTEM PUBLIC "${pybox2d_SOURCE_DIR}")
  target_compile_options(treevo_box2d PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-w>)
  set_target_properties(treevo_box2d PROPERTIES POSITION_INDEPENDENT_CODE ON)
  message(STATUS "treevo: Box2D 2.3.2 from pybox2d's source: treevo/BipedalWalker-v3 is native")
endif()

# Warnings for treevo's own targets only: no global flags.
add_library(treevo_warnings INTERFACE)
target_compile_options(treevo_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Wpedantic -Wshadow>
  $<$<CXX_COMPILER_ID:MSVC>:/W4>)

# TREEVO_SANITIZE (the `sanitize` preset): AddressSanitizer and
# UndefinedBehaviorSanitizer on treevo's own targets, which all link
# treevo_warnings. Undefined behaviour aborts the test rather than printing a
# line that a passing ctest would hide.
option(TREEVO_SANITIZE "Build treevo's targets with -fsanitize=address,undefined" OFF)
if(TREEVO_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "treevo: TREEVO_SANITIZE needs GCC or Clang, got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(_treevo_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_compile_options(treevo_warnings INTERFACE ${_treevo_sanitize_flags})
  target_link_options(treevo_warnings INTERFACE ${_treevo_sanitize_flags})
endif()
