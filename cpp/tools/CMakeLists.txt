# treevo-eval: a saved policy evaluated, driven through a pipe or benchmarked
# without Python. nlohmann-json (Debian: nlohmann-json3-dev) is needed here
# only, never for `pip install .`, which leaves TREEVO_BUILD_TOOLS off.
find_package(nlohmann_json 3 REQUIRED)

add_executable(treevo-eval
  treevo_eval.cpp
  options.cpp
  policy_file.cpp
  json_value.cpp
  observation_line.cpp
  evaluate_mode.cpp
  stdin_mode.cpp
  bench_mode.cpp)
target_link_libraries(treevo-eval PRIVATE treevo::core nlohmann_json::nlohmann_json treevo_warnings)
target_compile_definitions(treevo-eval PRIVATE TREEVO_VERSION="${PROJECT_VERSION}")
install(TARGETS treevo-eval RUNTIME)
