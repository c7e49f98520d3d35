#pragma once
#include <memory>

#include "treevo/function.hpp"

namespace treevo {

// A node of a full binary tree: a leaf, or an internal node with exactly two
// children whose function's first output is the split value.
struct Node {
  explicit Node(Function f) : fn(std::move(f)) {}

  Function fn;
  Node* parent = nullptr;
  std::unique_ptr<Node> left;
  std::unique_ptr<Node> right;
  int subtree_weights = 0;  // learnable weights in this subtree, itself included
  int subtree_nodes = 1;    // nodes in this subtree, itself included

  bool is_leaf() const { return !left; }
};

}  // namespace treevo
