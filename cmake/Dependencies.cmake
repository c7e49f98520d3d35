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
