#pragma once
// Human-readable forms of a tree: nested if/else rules and Graphviz DOT.
#include <string>
#include <vector>

#include "treevo/tree.hpp"

namespace treevo {

struct RenderOptions {
  // Names for the inputs; x0, x1, ... where empty.
  std::vector<std::string> input_names;
  int precision = 3;
};

// if 0.31*x0 - 1.2*x3 + 0.1 >= 0:
//     return logistic(...)
// else:
//     ...
std::string to_rules(const Tree& tree, const RenderOptions& options = {});
std::string to_dot(const Tree& tree, const RenderOptions& options = {});

}  // namespace treevo
