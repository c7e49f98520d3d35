#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "eigen_assertions.hpp"
#include "random_trees.hpp"
#include "spec_builders.hpp"
#include "treevo/tree.hpp"

namespace treevo {
namespace {

using testing::constant_leaf;
using testing::random_observation;
using testing::random_observations;
using testing::random_tree;
using testing::RowMajorMatrix;
using testing::split_spec;
using testing::to_eigen;

//   0: x0 >= 0 ?
//     1: x1 - 1 >= 0 ?
//       2: [10]
//       3: [20]
//     4: [30]
Value five_node_spec() {
  return split_spec({1, 0, 0}, split_spec({0, 1, -1}, constant_leaf(2, {10}), constant_leaf(2, {20})),
                    constant_leaf(2, {30}));
}

double output_for(Tree& tree, double x0, double x1) { return tree.activate(Eigen::Vector2d(x0, x1))[0]; }

TEST(Tree, ConstructorMakesOneRandomLeaf) {
  Tree tree(3, 2, FunctionKind::perceptron, FunctionKind::linear, 5);
  EXPECT_EQ(tree.inputs(), 3);
  EXPECT_EQ(tree.outputs(), 2);
  EXPECT_EQ(tree.num_nodes(), 1);
  EXPECT_EQ(tree.num_leaves(), 1);
  EXPECT_EQ(tree.num_weights(), 8);
  EXPECT_EQ(tree.depth(), 0);
  EXPECT_EQ(tree.split_kind(), FunctionKind::linear);
  EXPECT_TRUE(tree.root().is_leaf());
  EXPECT_EQ(tree.root().fn.kind(), FunctionKind::perceptron);
  EXPECT_EQ(tree.root().parent, nullptr);
  for (double w : tree.get_weights()) {
    EXPECT_GE(w, -1.0);
    EXPECT_LE(w, 1.0);
  }
}

TEST(Tree, SameSeedSameWeightsOtherSeedOtherWeights) {
  const Tree a(6, 3, FunctionKind::linear, FunctionKind::linear, 42);
  const Tree b(6, 3, FunctionKind::linear, FunctionKind::linear, 42);
  const Tree c(6, 3, FunctionKind::linear, FunctionKind::linear, 43);
  EXPECT_EIGEN_EQ(a.get_weights(), b.get_weights());
  EXPECT_NE(a.get_weights(), c.get_weights());
}

TEST(Tree, ConstructorRejectsNonLinearSplits) {
  EXPECT_THROW(Tree(2, 1, FunctionKind::linear, FunctionKind::constant, 0), std::invalid_argument);
  EXPECT_THROW(Tree(2, 1, FunctionKind::linear, FunctionKind::perceptron, 0), std::invalid_argument);
}

TEST(Tree, ConstructorRejectsEmptyShapes) {
  EXPECT_THROW(Tree(0, 1, FunctionKind::linear, FunctionKind::linear, 0), std::invalid_argument);
  EXPECT_THROW(Tree(1, 0, FunctionKind::linear, FunctionKind::linear, 0), std::invalid_argument);
}

TEST(Tree, SizesOfAHandBuiltTree) {
  const Tree tree = Tree::from_spec(five_node_spec());
  EXPECT_EQ(tree.num_nodes(), 5);
  EXPECT_EQ(tree.num_leaves(), 3);
  EXPECT_EQ(tree.num_weights(), 3 + 3 + 1 + 1 + 1);
  EXPECT_EQ(tree.depth(), 2);
  EXPECT_EQ(tree.inputs(), 2);
  EXPECT_EQ(tree.outputs(), 1);
}

TEST(Tree, DepthIsTheLongestPath) {
  // A right-leaning chain of three splits.
  const Value chain =
      split_spec({1, 0}, constant_leaf(1, {1}),
                 split_spec({1, 0}, constant_leaf(1, {2}),
                            split_spec({1, 0}, constant_leaf(1, {3}), constant_leaf(1, {4}))));
  EXPECT_EQ(Tree::from_spec(chain).depth(), 3);
}

TEST(Tree, ActivationFollowsTheSplits) {
  Tree tree = Tree::from_spec(five_node_spec());
  EXPECT_EQ(output_for(tree, 1, 2), 10);
  EXPECT_EQ(output_for(tree, 1, 0), 20);
  EXPECT_EQ(output_for(tree, -1, 5), 30);
  EXPECT_EQ(output_for(tree, -1e-300, 5), 30);
}

TEST(Tree, SplitValueOfExactlyZeroGoesLeft) {
  Tree tree = Tree::from_spec(five_node_spec());
  EXPECT_EQ(output_for(tree, 0.0, 1.0), 10);   // both splits are exactly 0
  EXPECT_EQ(output_for(tree, -0.0, 1.0), 10);  // -0.0 >= 0 as well
  EXPECT_EQ(output_for(tree, 0.0, std::nextafter(1.0, 0.0)), 20);
}

TEST(Tree, LeafIndexIsThePreOrderIndexOfTheLeafReached) {
  const Tree tree = Tree::from_spec(five_node_spec());
  EXPECT_EQ(tree.leaf_index(Eigen::Vector2d(1, 2)), 2);
  EXPECT_EQ(tree.leaf_index(Eigen::Vector2d(1, 0)), 3);
  EXPECT_EQ(tree.leaf_index(Eigen::Vector2d(-1, 5)), 4);
  EXPECT_EQ(tree.leaf_index(Eigen::Vector2d(0, 1)), 2);
  EXPECT_EQ(Tree(3, 1, FunctionKind::linear, FunctionKind::linear, 0).leaf_index(Eigen::Vector3d(1, 2, 3)), 0);
}

TEST(Tree, LeafIndexCountsNothing) {
  const Tree tree = Tree::from_spec(five_node_spec());
  (void)tree.leaf_index(Eigen::Vector2d(1, 2));
  EXPECT_EQ(tree.activation_counts(), std::vector<std::uint64_t>(5, 0));
}

TEST(Tree, ActivationCountsEveryNodeOnThePath) {
  Tree tree = Tree::from_spec(five_node_spec());
  output_for(tree, 1, 2);   // 0, 1, 2
  output_for(tree, 1, 0);   // 0, 1, 3
  output_for(tree, -1, 0);  // 0, 4
  output_for(tree, 5, 5);   // 0, 1, 2
  EXPECT_EQ(tree.activation_counts(), (std::vector<std::uint64_t>{4, 3, 2, 1, 1}));
  tree.reset_activation_counts();
  EXPECT_EQ(tree.activation_counts(), std::vector<std::uint64_t>(5, 0));
}

TEST(Tree, ActivationReturnsTheReachedLeafsOutput) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    SCOPED_TRACE(seed);
    Tree tree = random_tree(seed);
    const std::vector<const Node*> nodes = tree.nodes_preorder();
    Rng rng(seed);
    for (int i = 0; i < 20; ++i) {
      const Eigen::VectorXd obs = random_observation(rng, tree.inputs());
      const int leaf = tree.leaf_index(obs);
      ASSERT_TRUE(nodes[leaf]->is_leaf());
      Function fn = nodes[leaf]->fn;
      Eigen::VectorXd expected(tree.outputs());
      fn.evaluate(obs, expected);
      EXPECT_EIGEN_EQ(tree.activate(obs), expected);
    }
  }
}

TEST(Tree, FloatAndDoubleObservationsGiveIdenticalResults) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    SCOPED_TRACE(seed);
    Tree tree = random_tree(seed);
    Rng rng(seed + 1000);
    for (int i = 0; i < 20; ++i) {
      const Eigen::VectorXf obs = random_observation(rng, tree.inputs()).cast<float>();
      const Eigen::VectorXd widened = obs.cast<double>();
      const Eigen::VectorXd from_float = tree.activate(obs.data());
      const Eigen::VectorXd from_double = tree.activate(widened.data());
      const Eigen::VectorXd from_ref = tree.activate(widened);
      EXPECT_EIGEN_EQ(from_float, from_double);
      EXPECT_EIGEN_EQ(from_ref, from_double);
    }
  }
}

TEST(Tree, SpanActivationChecksTheLength) {
  Tree tree = random_tree(3);
  const int n = tree.inputs();
  EXPECT_THROW(tree.activate(std::vector<double>(static_cast<std::size_t>(n + 1), 0.5)), std::invalid_argument);
  EXPECT_THROW(tree.activate(std::vector<double>(static_cast<std::size_t>(n - 1), 0.5)), std::invalid_argument);
  const std::vector<double> obs(static_cast<std::size_t>(n), 0.5);
  const Eigen::VectorXd from_span = tree.activate(std::span<const double>(obs));
  EXPECT_EIGEN_EQ(from_span, tree.activate(obs.data()));
}

TEST(Tree, FailedSpanActivationCountsNothing) {
  Tree tree = Tree::from_spec(five_node_spec());
  EXPECT_THROW(tree.activate(std::vector<double>{1.0}), std::invalid_argument);
  EXPECT_EQ(tree.activation_counts(), std::vector<std::uint64_t>(5, 0));
}

template <class Scalar>
void expect_batch_equals_rows(std::uint64_t seed) {
  Tree tree = random_tree(seed);
  Tree row_by_row = tree;
  Rng rng(seed);
  const int rows = 37;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> obs =
      random_observations(rng, rows, tree.inputs()).cast<Scalar>();
  RowMajorMatrix batch(rows, tree.outputs());
  tree.activate_batch(obs.data(), rows, batch.data());
  RowMajorMatrix expected(rows, tree.outputs());
  for (int r = 0; r < rows; ++r) expected.row(r) = row_by_row.activate(obs.row(r).data()).transpose();
  EXPECT_EIGEN_EQ(batch, expected);
  EXPECT_EQ(tree.activation_counts(), row_by_row.activation_counts());
}

TEST(Tree, BatchActivationEqualsRowByRow) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    SCOPED_TRACE(seed);
    expect_batch_equals_rows<double>(seed);
    expect_batch_equals_rows<float>(seed);
  }
}

TEST(Tree, EmptyBatchWritesNothing) {
  Tree tree = random_tree(4);
  double sentinel = 123.0;
  const double obs = 0.0;
  tree.activate_batch(&obs, 0, &sentinel);
  EXPECT_EQ(sentinel, 123.0);
}

TEST(Tree, WeightsArePreOrderOverNodes) {
  const Tree tree = Tree::from_spec(five_node_spec());
  Eigen::VectorXd expected(9);
  expected << 1, 0, 0, 0, 1, -1, 10, 20, 30;
  EXPECT_EIGEN_EQ(tree.get_weights(), expected);
}

TEST(Tree, FlatVectorStartsWithTheRootsWeights) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const Tree tree = random_tree(seed);
    const Function& root = tree.root().fn;
    EXPECT_EIGEN_EQ(tree.get_weights().head(root.num_weights()), to_eigen(root.weights())) << seed;
  }
}

TEST(Tree, FixedNodesAreLeftOutOfTheFlatVector) {
  Value spec = five_node_spec();
  testing::at(spec, {"left", "learnable"}) = false;
  Tree tree = Tree::from_spec(spec);
  EXPECT_EQ(tree.num_weights(), 6);
  Eigen::VectorXd expected(6);
  expected << 1, 0, 0, 10, 20, 30;
  EXPECT_EIGEN_EQ(tree.get_weights(), expected);

  const std::vector<double> update{-1, 0, 0, 11, 21, 31};
  tree.set_weights(update);
  EXPECT_EIGEN_EQ(tree.get_weights(), to_eigen(update));
  EXPECT_EIGEN_EQ(to_eigen(tree.nodes_preorder()[1]->fn.weights()), Eigen::Vector3d(0, 1, -1));
  EXPECT_EQ(output_for(tree, 1, 2), 31);  // the root now sends x0 = 1 right
}

TEST(Tree, SetThenGetWeightsRoundTrips) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    Tree tree = random_tree(seed);
    Rng rng(seed);
    Eigen::VectorXd w(tree.num_weights());
    for (double& x : w) x = rng.uniform(-5, 5);
    tree.set_weights(testing::as_span(w));
    EXPECT_EIGEN_EQ(tree.get_weights(), w) << seed;
  }
}

TEST(Tree, SetWeightsChangesThePolicy) {
  Tree tree = Tree::from_spec(five_node_spec());
  tree.set_weights(std::vector<double>{1, 0, 0, 0, 1, -1, 10, 20, 99});
  EXPECT_EQ(output_for(tree, -1, 0), 99);
}

TEST(Tree, SetWeightsWithTheWrongLengthThrowsAndChangesNothing) {
  Tree tree = random_tree(9);
  const Eigen::VectorXd before = tree.get_weights();
  const auto n = static_cast<std::size_t>(tree.num_weights());
  EXPECT_THROW(tree.set_weights(std::vector<double>(n - 1, 0.25)), std::invalid_argument);
  EXPECT_THROW(tree.set_weights(std::vector<double>(n + 1, 0.25)), std::invalid_argument);
  EXPECT_EIGEN_EQ(tree.get_weights(), before);
}

TEST(Tree, SetWeightsWithANonFiniteValueThrowsAndChangesNothing) {
  Tree tree = random_tree(9);
  const Eigen::VectorXd before = tree.get_weights();
  // Bad value last: a tree that wrote as it went would have changed by now.
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::vector<double> w(static_cast<std::size_t>(tree.num_weights()), 0.25);
    w.back() = bad;
    EXPECT_THROW(tree.set_weights(w), std::invalid_argument);
    EXPECT_EIGEN_EQ(tree.get_weights(), before);
  }
}

TEST(Tree, NodesPreorderWalksEveryNodeOnce) {
  const Tree tree = Tree::from_spec(five_node_spec());
  const std::vector<const Node*> nodes = tree.nodes_preorder();
  ASSERT_EQ(nodes.size(), 5u);
  EXPECT_EQ(nodes[0], &tree.root());
  EXPECT_EQ(nodes[1], tree.root().left.get());
  EXPECT_EQ(nodes[2], tree.root().left->left.get());
  EXPECT_EQ(nodes[3], tree.root().left->right.get());
  EXPECT_EQ(nodes[4], tree.root().right.get());
}

TEST(Tree, CopyIsDeep) {
  Tree original = random_tree(11);
  Tree copy = original;
  EXPECT_NE(&copy.root(), &original.root());
  EXPECT_EQ(copy.to_spec(), original.to_spec());
  const Value before = original.to_spec();

  Eigen::VectorXd w = copy.get_weights();
  w.array() += 1.0;
  copy.set_weights(testing::as_span(w));
  Rng rng(1);
  for (int i = 0; i < 10; ++i) copy.activate(random_observation(rng, copy.inputs()));
  copy.add_node(rng);
  EXPECT_EQ(original.to_spec(), before);
}

TEST(Tree, CopyHasItsOwnConsistentStructure) {
  const Tree original = random_tree(12);
  const Tree copy = original;
  const std::vector<const Node*> a = original.nodes_preorder();
  const std::vector<const Node*> b = copy.nodes_preorder();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NE(a[i], b[i]);
    EXPECT_EQ(b[i]->subtree_nodes, a[i]->subtree_nodes);
    EXPECT_EQ(b[i]->subtree_weights, a[i]->subtree_weights);
    for (const Node* child : {b[i]->left.get(), b[i]->right.get()})
      if (child) {
        EXPECT_EQ(child->parent, b[i]);
      }
  }
  EXPECT_EQ(b[0]->parent, nullptr);
}

TEST(Tree, CopyAssignmentIsDeep) {
  const Tree source = random_tree(13);
  Tree target = random_tree(14);
  target = source;
  EXPECT_EQ(target.to_spec(), source.to_spec());
  EXPECT_EQ(target.inputs(), source.inputs());
  EXPECT_EQ(target.outputs(), source.outputs());
  Rng rng(2);
  target.add_node(rng);
  EXPECT_EQ(source.num_nodes() + 2, target.num_nodes());
  // The scratch buffers follow the new shape.
  const Eigen::VectorXf obs = Eigen::VectorXf::Constant(target.inputs(), 0.5f);
  EXPECT_EQ(target.activate(obs.data()).size(), source.outputs());
}

TEST(Tree, MovedTreeKeepsThePolicy) {
  Tree original = random_tree(15);
  const Value spec = original.to_spec();
  Tree moved = std::move(original);
  EXPECT_EQ(moved.to_spec(), spec);
  Tree assigned = random_tree(16);
  assigned = std::move(moved);
  EXPECT_EQ(assigned.to_spec(), spec);
}

TEST(GrowthStrategy, ParsesAndPrints) {
  EXPECT_EQ(parse_growth_strategy("random"), GrowthStrategy::random);
  EXPECT_EQ(parse_growth_strategy("most-activated"), GrowthStrategy::most_activated);
  EXPECT_EQ(to_string(GrowthStrategy::random), "random");
  EXPECT_EQ(to_string(GrowthStrategy::most_activated), "most-activated");
  EXPECT_THROW(parse_growth_strategy("most_activated"), std::invalid_argument);
  EXPECT_THROW(parse_growth_strategy(""), std::invalid_argument);
}

}  // namespace
}  // namespace treevo
