// treevo-eval: a saved treevo policy without Python. Evaluates it on a native
// environment, drives it through a pipe (--stdin), or measures it (--bench).
// `treevo-eval --help` documents the modes and the exit statuses.
#include <exception>
#include <iostream>
#include <string_view>
#include <vector>

#include "errors.hpp"
#include "modes.hpp"
#include "options.hpp"
#include "policy_file.hpp"

#ifndef TREEVO_VERSION
#define TREEVO_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace treevo::eval;
  // Unsynchronised iostreams: --stdin reads and writes through std::cin and
  // std::cout only, and is much faster this way.
  std::ios::sync_with_stdio(false);
  try {
    const std::vector<std::string_view> args(argv + 1, argv + argc);
    const Options options = parse_options(args);
    switch (options.mode) {
      case Mode::help:
        std::cout << usage_text();
        return kExitOk;
      case Mode::version:
        std::cout << "treevo-eval " << TREEVO_VERSION << '\n';
        return kExitOk;
      default:
        break;
    }
    treevo::Policy policy = read_policy_file(options.policy_path);
    switch (options.mode) {
      case Mode::stdin_actions:
        return act_on_stdin(policy);
      case Mode::bench:
        return bench(policy, options);
      default:
        return evaluate_episodes(policy, options);
    }
  } catch (const UsageError& e) {
    std::cerr << "treevo-eval: " << e.what() << "\nTry 'treevo-eval --help'.\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "treevo-eval: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "treevo-eval: " << e.what() << '\n';
    return kExitFailure;
  }
}
