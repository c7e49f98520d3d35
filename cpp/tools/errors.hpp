#pragma once
// The failures treevo-eval reports, by the exit status each one gets.
#include <stdexcept>

namespace treevo::eval {

// Exit statuses, as documented in --help.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // the policy file, the environment, or writing the output
inline constexpr int kExitBadInput = 2;  // the command line, or an observation on stdin

// A malformed command line: reported with a pointer to --help.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad observation line in --stdin mode ("stdin line 3: ...").
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace treevo::eval
