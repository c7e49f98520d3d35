#pragma once
// Random trees (grown by random growth from a seed) and random observations.
#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "eigen_assertions.hpp"
#include "treevo/function.hpp"
#include "treevo/rng.hpp"
#include "treevo/tree.hpp"
#include "treevo/value.hpp"

namespace treevo::testing {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Uniform in [low, high].
inline int random_int(Rng& rng, int low, int high) {
  return low + static_cast<int>(rng.next() % static_cast<std::uint64_t>(high - low + 1));
}

inline FunctionKind random_kind(Rng& rng) { return static_cast<FunctionKind>(random_int(rng, 0, 2)); }

// Grown from one leaf to `nodes` nodes by random growth; then every weight is
// redrawn so that the copies growth made differ from their originals.
inline Tree grow_random_tree(int inputs, int outputs, FunctionKind leaf, int nodes, std::uint64_t seed) {
  Rng rng(seed);
  Tree tree(inputs, outputs, leaf, FunctionKind::linear, rng.next());
  while (tree.num_nodes() < nodes) tree.add_node(rng);
  Eigen::VectorXd weights(tree.num_weights());
  for (double& w : weights) w = rng.uniform(-2.0, 2.0);
  tree.set_weights(as_span(weights));
  return tree;
}

// Random inputs (1..24), outputs (1..6), leaf kind and size (1..max_nodes).
inline Tree random_tree(std::uint64_t seed, int max_nodes = 31) {
  Rng rng(seed);
  const int inputs = random_int(rng, 1, 24);
  const int outputs = random_int(rng, 1, 6);
  const FunctionKind leaf = random_kind(rng);
  const int nodes = 1 + 2 * random_int(rng, 0, (max_nodes - 1) / 2);
  return grow_random_tree(inputs, outputs, leaf, nodes, rng.next());
}

namespace detail {

inline Value* member(Value& object, std::string_view key) {
  for (auto& [name, value] : object.as_object())
    if (name == key) return &value;
  return nullptr;
}

inline void randomize_flags(Value& node, Rng& rng) {
  *member(node, "learnable") = rng.uniform01() >= 0.25;
  *member(node, "activations") = static_cast<std::int64_t>(rng.next() % 1'000'000'000);
  if (rng.uniform01() < 0.25) {
    const double low = rng.uniform(-1.0, 0.5);
    node.as_object().emplace_back("range", Value::Array{low, low + rng.uniform(0.0, 1.5)});
  }
  for (const char* child : {"left", "right"})
    if (Value* c = member(node, child)) randomize_flags(*c, rng);
}

}  // namespace detail

// The same tree with about a quarter of its nodes fixed, a quarter given an
// output range, and random activation counts everywhere.
inline Tree with_random_flags(const Tree& tree, std::uint64_t seed) {
  Rng rng(seed);
  Value spec = tree.to_spec();
  detail::randomize_flags(spec, rng);
  return Tree::from_spec(spec);
}

// Mostly uniform in [-3, 3], with some exact zeros of either sign.
inline Eigen::VectorXd random_observation(Rng& rng, int inputs) {
  Eigen::VectorXd obs(inputs);
  for (double& x : obs) {
    const double kind = rng.uniform01();
    x = kind < 0.05 ? 0.0 : kind < 0.08 ? -0.0 : rng.uniform(-3.0, 3.0);
  }
  return obs;
}

inline RowMajorMatrix random_observations(Rng& rng, int rows, int inputs) {
  RowMajorMatrix obs(rows, inputs);
  for (int r = 0; r < rows; ++r) obs.row(r) = random_observation(rng, inputs).transpose();
  return obs;
}

// Row r is tree.activate(row r of obs); n x outputs.
inline Eigen::MatrixXd activate_rows(Tree& tree, const RowMajorMatrix& obs) {
  Eigen::MatrixXd out(obs.rows(), tree.outputs());
  for (Eigen::Index r = 0; r < obs.rows(); ++r) out.row(r) = tree.activate(obs.row(r).data()).transpose();
  return out;
}

}  // namespace treevo::testing
