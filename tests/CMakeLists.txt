find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(treevo_tests
  cpp/test_action_space.cpp
  cpp/test_axis.cpp
  cpp/test_bipedal_walker.cpp
  cpp/test_envs.cpp
  cpp/test_function.cpp
  cpp/test_growth.cpp
  cpp/test_json_text.cpp
  cpp/test_mujoco.cpp
  cpp/test_policy.cpp
  cpp/test_render.cpp
  cpp/test_rollout.cpp
  cpp/test_spec.cpp
  cpp/test_tree.cpp)
target_link_libraries(treevo_tests PRIVATE treevo::core GTest::gtest_main treevo_warnings)
gtest_discover_tests(treevo_tests)

# The units once more with libmujoco loaded, when the Python configuring this has the mujoco wheel
# (tests/run_all.sh installs it): the env contract tests then cover the MuJoCo envs too.
find_package(Python 3.9 COMPONENTS Interpreter QUIET)
if(Python_Interpreter_FOUND)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c "import importlib.util, pathlib; s = importlib.util.find_spec('mujoco'); \
print(min(pathlib.Path(s.submodule_search_locations[0]).glob('libmujoco.so.*')) if s else '')"
    OUTPUT_VARIABLE _treevo_libmujoco OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_treevo_libmujoco)
    add_test(NAME treevo_tests_with_mujoco COMMAND treevo_tests)
    set_tests_properties(treevo_tests_with_mujoco PROPERTIES ENVIRONMENT "TREEVO_MUJOCO_LIB=${_treevo_libmujoco}")
    message(STATUS "treevo: the units run once more on ${_treevo_libmujoco}")
  endif()
endif()

# Its own binary: it replaces global operator new to count allocations.
add_executable(treevo_allocation_tests cpp/test_no_allocation.cpp)
target_link_libraries(treevo_allocation_tests PRIVATE treevo::core GTest::gtest_main treevo_warnings)
gtest_discover_tests(treevo_allocation_tests)

# pytest runs against the installed package (`pip install .`), so one ctest
# covers both languages and exercises what users actually install.
option(TREEVO_TEST_PYTHON "Register the pytest suite with ctest" ON)
if(TREEVO_TEST_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter)
  add_test(NAME pytest
    COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/python"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  # tests/python/test_treevo_eval.py runs the treevo-eval built here.
  if(TARGET treevo-eval)
    set_tests_properties(pytest PROPERTIES ENVIRONMENT "TREEVO_EVAL=$<TARGET_FILE:treevo-eval>")
  endif()
endif()
