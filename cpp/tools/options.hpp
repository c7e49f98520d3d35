#pragma once
// treevo-eval's command line.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace treevo::eval {

enum class Mode {
  evaluate,       // episodes on a native environment (the default)
  stdin_actions,  // observations in on stdin, actions out on stdout
  bench,          // activations per second
  help,
  version,
};

struct Options {
  Mode mode = Mode::evaluate;
  std::string policy_path;
  std::optional<std::string> env_id;  // default: the policy file's env_id
  int episodes = 100;
  std::uint64_t seed = 0;
  std::optional<int> max_steps;  // default: the env's time limit
  bool json = false;
  double seconds = 1.0;  // --bench measuring time
};

// The arguments after the program name. Throws UsageError naming the
// offending argument (unknown flags, missing or malformed values, flags that
// do not apply to the chosen mode).
Options parse_options(std::span<const std::string_view> args);

std::string usage_text();

}  // namespace treevo::eval
