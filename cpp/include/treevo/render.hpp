#pragma once
// Human-readable forms of a tree: nested if/else rules and Graphviz DOT.
#include <optional>
#include <string>
#include <vector>

#include "treevo/action_space.hpp"
#include "treevo/tree.hpp"

namespace treevo {

struct RenderOptions {
  // Names for the inputs; x0, x1, ... where empty.
  std::vector<std::string> input_names;
  int precision = 3;
  // With a discrete action space, a constant leaf is one action and prints as it ("main_engine",
  // or "action 2" where action_names has no name for it), decoded as the policy decodes it.
  std::optional<ActionSpace> actions;
  std::vector<std::string> action_names;
};

// if 0.31*x0 - 1.2*x3 + 0.1 >= 0:
//     return logistic(...)
// else:
//     ...
std::string to_rules(const Tree& tree, const RenderOptions& options = {});
std::string to_dot(const Tree& tree, const RenderOptions& options = {});

}  // namespace treevo
