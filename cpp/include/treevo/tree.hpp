#pragma once
// The binary-tree policy model: activation (thesis Algorithm 2), flat weights
// in pre-order, and function-preserving growth (Algorithms 3 and 4).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "treevo/function.hpp"
#include "treevo/node.hpp"
#include "treevo/rng.hpp"
#include "treevo/value.hpp"

namespace treevo {

// Where add_node inserts: the thesis' random walk, or the leaf reached most
// often (ties: first in pre-order).
enum class GrowthStrategy { random, most_activated };
std::string_view to_string(GrowthStrategy strategy);
GrowthStrategy parse_growth_strategy(std::string_view name);

// For every index of the grown flat weight vector, the index in the old
// vector its value came from (kept or copied), or -1 where it is new.
using GrowthMap = std::vector<std::int64_t>;

class Tree {
 public:
  // A single leaf of kind `leaf`; internal nodes created by growth use `split`
  // (linear or axis). Weights are drawn uniformly in [-1, 1] from `seed`.
  Tree(int inputs, int outputs, FunctionKind leaf, FunctionKind split, std::uint64_t seed);
  // Takes ownership of a validated node structure.
  Tree(std::unique_ptr<Node> root, FunctionKind split);

  Tree(const Tree& other);
  Tree& operator=(const Tree& other);
  Tree(Tree&&) noexcept = default;
  Tree& operator=(Tree&&) noexcept = default;
  ~Tree() = default;

  int inputs() const { return root_->fn.inputs(); }
  int outputs() const { return outputs_; }
  int num_nodes() const { return root_->subtree_nodes; }
  int num_leaves() const { return (num_nodes() + 1) / 2; }
  int num_weights() const { return root_->subtree_weights; }
  // Edges on the longest root-to-leaf path: 0 for a single leaf.
  int depth() const;
  // The kind of split growth creates: linear (the thesis' hyperplane, copied
  // from the leaf's old parent) or axis (a feature drawn at random, a fresh
  // threshold). A tree read from a spec keeps its root's kind, else linear.
  FunctionKind split_kind() const { return split_; }
  void set_split_kind(FunctionKind split);
  // True when some split is axis-aligned: such a policy is written as version 2.
  bool has_axis_splits() const;
  const Node& root() const { return *root_; }

  // Activation (Algorithm 2). The result refers to storage inside the tree,
  // valid until the next call. No heap allocation.
  const Eigen::VectorXd& activate(const Eigen::Ref<const Eigen::VectorXd>& obs);
  const Eigen::VectorXd& activate(const float* obs);
  const Eigen::VectorXd& activate(const double* obs);
  // Checks the length, then activates (std::invalid_argument on a mismatch).
  const Eigen::VectorXd& activate(std::span<const double> obs);
  // The pre-order index of the leaf an observation reaches (counts nothing).
  int leaf_index(const Eigen::Ref<const Eigen::VectorXd>& obs) const;

  // Rows of `obs` (n x inputs, row-major) into rows of `out` (n x outputs).
  template <class Scalar>
  void activate_batch(const Scalar* obs, std::int64_t rows, double* out) {
    for (std::int64_t r = 0; r < rows; ++r) {
      const Eigen::VectorXd& y = activate(obs + r * inputs());
      Eigen::Map<Eigen::VectorXd>(out + r * outputs_, outputs_) = y;
    }
  }

  // Flat learnable weights, pre-order over nodes.
  Eigen::VectorXd get_weights() const;
  // Exactly num_weights() finite values, else std::invalid_argument and the
  // tree is unchanged.
  void set_weights(std::span<const double> weights);

  // Rewrites `weights` (num_weights() values in this tree's flat layout),
  // written for functions that read the normalised observation
  // (x - shift) * scale, into weights for functions that read x itself: the
  // same policy up to rounding, since every split and leaf is linear in its
  // input before its nonlinearity. std::invalid_argument on wrong lengths.
  void fold_input_scaling(std::span<double> weights, std::span<const double> shift,
                          std::span<const double> scale) const;

  // Rewrites `weights` so that every leaf outputs scale * y + offset where it
  // output y: the leaves must be linear or constant (a perceptron's logistic
  // does not commute with it), else std::invalid_argument.
  void fold_leaf_outputs(std::span<double> weights, double scale, double offset) const;
  // What each flat weight is: an entry of a linear or perceptron function's W
  // (it multiplies an input), such a function's bias, or a constant leaf's
  // output. A sparse policy drops the first two (treevo simplify).
  enum class WeightRole : std::int8_t { input_term = 0, bias = 1, constant = 2 };
  std::vector<WeightRole> weight_roles() const;
  // For each flat weight, the feature it is the threshold of when it belongs
  // to an axis split, else -1 (treevo refine moves a threshold in units of its
  // feature's spread).
  std::vector<int> axis_features() const;

  // Algorithm 3: walk from the root choosing a side at random (left when the
  // draw is >= 0.5) to a leaf; returns its pre-order index.
  int pick_random_leaf(Rng& rng) const;
  int most_activated_leaf() const;
  // Algorithm 4 at the leaf with pre-order index `leaf`: the policy is
  // unchanged bit for bit; exactly two nodes are added.
  GrowthMap add_node_at(int leaf, Rng& rng);
  GrowthMap add_node(Rng& rng, GrowthStrategy strategy = GrowthStrategy::random);

  // Pre-order.
  std::vector<std::uint64_t> activation_counts() const;
  void reset_activation_counts();
  std::vector<const Node*> nodes_preorder() const;

  // The plain nested description of the policy-file NODE format.
  Value to_spec() const;
  // Validates everything (kinds, sizes, weights, full-binary structure) and
  // throws SpecError naming the field below `path`.
  static Tree from_spec(const Value& spec, const std::string& path = "tree");

 private:
  void allocate_scratch();

  std::unique_ptr<Node> root_;
  FunctionKind split_ = FunctionKind::linear;
  int outputs_ = 0;
  Eigen::VectorXd input_;   // float observations are widened into this
  Eigen::VectorXd output_;  // the leaf output handed back by activate
};

}  // namespace treevo
