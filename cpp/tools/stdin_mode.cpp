// The pipe protocol: one observation per stdin line, one action per stdout
// line, flushed at once so a controlling program can wait for each answer.
#include <charconv>
#include <iostream>
#include <string>
#include <vector>

#include "errors.hpp"
#include "modes.hpp"
#include "observation_line.hpp"

namespace treevo::eval {

namespace {

// Shortest text that reads back to the same double (as Python's repr), so a
// reader recovers exactly the action Policy.act computes.
void append_number(std::string& out, double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, result.ptr);
}

}  // namespace

int act_on_stdin(Policy& policy) {
  std::vector<double> obs(static_cast<std::size_t>(policy.tree().inputs()));
  std::vector<double> action(static_cast<std::size_t>(policy.action_space().tree_outputs()));
  const bool discrete = policy.action_space().is_discrete();
  std::string line;
  std::string out;
  for (std::size_t number = 1; std::getline(std::cin, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // a Windows writer's line ending
    parse_observation(line, number, obs);
    out.clear();
    if (discrete) {
      out = std::to_string(policy.act_discrete(obs.data()));
    } else {
      policy.act_box(obs.data(), action.data());
      for (std::size_t i = 0; i < action.size(); ++i) {
        if (i > 0) out += ' ';
        append_number(out, action[i]);
      }
    }
    out += '\n';
    std::cout.write(out.data(), static_cast<std::streamsize>(out.size()));
    std::cout.flush();
    if (!std::cout) {
      std::cerr << "treevo-eval: cannot write the action for stdin line " << number << '\n';
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace treevo::eval
