// add_node (thesis Algorithms 3 and 4): growth must keep the policy bit for
// bit, keep the bookkeeping consistent, and return a growth map the optimiser
// can trust. Most properties are checked over many random trees and seeds.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "eigen_assertions.hpp"
#include "random_trees.hpp"
#include "spec_builders.hpp"
#include "treevo/limits.hpp"
#include "treevo/tree.hpp"

namespace treevo {
namespace {

using testing::activate_rows;
using testing::constant_leaf;
using testing::random_observation;
using testing::random_observations;
using testing::random_tree;
using testing::split_spec;
using testing::to_eigen;

// One growth step and what is needed to check it.
struct Grown {
  std::string name;
  Tree before;
  Tree after;
  int leaf;  // pre-order index of L in `before`
  GrowthMap map;
};

// Random trees with distinct activation counts: even seeds get fixed nodes,
// output ranges and random counts from the spec, odd seeds are activated.
Tree random_case_tree(std::uint64_t seed, int max_nodes) {
  Tree tree = random_tree(seed, max_nodes);
  if (seed % 2 == 0) return testing::with_random_flags(tree, seed + 77);
  Rng rng(seed);
  for (int i = 0; i < 200; ++i) tree.activate(random_observation(rng, tree.inputs()));
  return tree;
}

Grown grow(const Tree& before, int leaf, std::uint64_t growth_seed, const std::string& name) {
  Tree after = before;
  Rng rng(growth_seed);
  GrowthMap map = after.add_node_at(leaf, rng);
  return {name, before, std::move(after), leaf, std::move(map)};
}

// add_node with the random strategy; the leaf it will pick is found on a copy of the Rng.
Grown grow_random(const Tree& before, std::uint64_t growth_seed, const std::string& name) {
  Rng rng(growth_seed);
  Rng probe = rng;
  const int leaf = before.pick_random_leaf(probe);
  Tree after = before;
  GrowthMap map = after.add_node(rng);
  return {name, before, std::move(after), leaf, std::move(map)};
}

const std::vector<Grown>& cases() {
  static const std::vector<Grown> all = [] {
    std::vector<Grown> out;
    for (std::uint64_t t = 0; t < 160; ++t) {
      const Tree before = random_case_tree(t, 31);
      const std::string name = "tree seed " + std::to_string(t);
      for (std::uint64_t g = 0; g < 4; ++g)
        out.push_back(grow_random(before, 1000 * t + g, name + ", growth seed " + std::to_string(1000 * t + g)));
      // Every leaf of some trees, so right children and deep leaves are covered too.
      if (t % 8 == 0) {
        const std::vector<const Node*> nodes = before.nodes_preorder();
        for (int i = 0; i < before.num_nodes(); ++i)
          if (nodes[i]->is_leaf()) out.push_back(grow(before, i, t + 5, name + ", at leaf " + std::to_string(i)));
      }
    }
    // Single leaves: growth makes a fresh root split.
    for (std::uint64_t t = 0; t < 40; ++t)
      out.push_back(grow_random(random_case_tree(t, 1), t, "single leaf, seed " + std::to_string(t)));
    return out;
  }();
  return all;
}

const Node* node(const Tree& tree, int index) { return tree.nodes_preorder().at(static_cast<std::size_t>(index)); }

// The pre-order index of L's parent in `before`, or -1 when L is the root.
int parent_index(const Grown& c) {
  const std::vector<const Node*> nodes = c.before.nodes_preorder();
  const Node* parent = nodes[c.leaf]->parent;
  if (!parent) return -1;
  return static_cast<int>(std::find(nodes.begin(), nodes.end(), parent) - nodes.begin());
}

bool leaf_was_left(const Grown& c) {
  const Node* leaf = node(c.before, c.leaf);
  return leaf->parent == nullptr || leaf->parent->left.get() == leaf;
}

// Where L and its copy L' sit in `after`: P takes L's index, L stays on its side.
int new_leaf_index(const Grown& c) { return leaf_was_left(c) ? c.leaf + 1 : c.leaf + 2; }
int copy_index(const Grown& c) { return leaf_was_left(c) ? c.leaf + 2 : c.leaf + 1; }

// Every old node other than L moves down by two once it comes after L.
int shifted(const Grown& c, int old_index) { return old_index < c.leaf ? old_index : old_index + 2; }

// Where each node's learnable weights start in the flat vector.
std::vector<int> weight_offsets(const Tree& tree) {
  std::vector<int> out;
  int offset = 0;
  for (const Node* n : tree.nodes_preorder()) {
    out.push_back(offset);
    offset += n->fn.num_learnable();
  }
  return out;
}

int count_nodes(const Node& n) { return n.is_leaf() ? 1 : 1 + count_nodes(*n.left) + count_nodes(*n.right); }

int count_weights(const Node& n) {
  return n.fn.num_learnable() + (n.is_leaf() ? 0 : count_weights(*n.left) + count_weights(*n.right));
}

void expect_consistent(const Tree& tree) {
  const std::vector<const Node*> nodes = tree.nodes_preorder();
  ASSERT_EQ(static_cast<int>(nodes.size()), tree.num_nodes());
  EXPECT_EQ(nodes[0]->parent, nullptr);
  int weights = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Node* n = nodes[i];
    SCOPED_TRACE("node " + std::to_string(i));
    EXPECT_EQ(n->subtree_nodes, count_nodes(*n));
    EXPECT_EQ(n->subtree_weights, count_weights(*n));
    EXPECT_EQ(static_cast<bool>(n->left), static_cast<bool>(n->right)) << "not a full binary tree";
    if (!n->is_leaf()) {
      EXPECT_EQ(n->left->parent, n);
      EXPECT_EQ(n->right->parent, n);
      EXPECT_EQ(n->fn.kind(), FunctionKind::linear);
      EXPECT_EQ(n->fn.outputs(), 1);
    } else {
      EXPECT_EQ(n->fn.outputs(), tree.outputs());
    }
    EXPECT_EQ(n->fn.inputs(), tree.inputs());
    weights += n->fn.num_learnable();
  }
  EXPECT_EQ(tree.num_weights(), weights);
  EXPECT_EQ(tree.num_leaves(), static_cast<int>(std::count_if(nodes.begin(), nodes.end(),
                                                              [](const Node* n) { return n->is_leaf(); })));
}

// Equal in everything but the activation count, weights bit for bit.
::testing::AssertionResult same_function(const Function& a, const Function& b) {
  if (a.kind() != b.kind())
    return ::testing::AssertionFailure() << "kinds " << to_string(a.kind()) << " and " << to_string(b.kind());
  if (a.inputs() != b.inputs() || a.outputs() != b.outputs())
    return ::testing::AssertionFailure() << "shapes " << a.inputs() << "->" << a.outputs() << " and " << b.inputs()
                                         << "->" << b.outputs();
  if (a.learnable() != b.learnable()) return ::testing::AssertionFailure() << "learnable flags differ";
  if (a.range() != b.range()) return ::testing::AssertionFailure() << "ranges differ";
  return testing::EigenEqual("a.weights()", "b.weights()", to_eigen(a.weights()), to_eigen(b.weights()));
}

// "Bit for bit" below rests on EXPECT_EIGEN_EQ being exact.
TEST(EigenAssertions, EqualIsBitForBitAndChecksShapes) {
  EXPECT_EIGEN_EQ(Eigen::Vector2d(0.1, -3.0), Eigen::Vector2d(0.1, -3.0));
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_EQ(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0, -0.0)),
                          "first difference at (1, 0): 0 vs -0");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_EQ(Eigen::Vector2d(1.0, 0.3), Eigen::Vector2d(1.0, std::nextafter(0.3, 1.0))),
                          "first difference at (1, 0)");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_EQ(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(3)),
                          "shapes differ: 2x1 vs 3x1");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_EQ(Eigen::RowVector2d::Zero(), Eigen::Vector2d::Zero()),
                          "shapes differ: 1x2 vs 2x1");
}

TEST(EigenAssertions, NearUsesTheToleranceAndRejectsNaN) {
  EXPECT_EIGEN_NEAR(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(1.0 + 1e-9, 2.0), 1e-8);
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(1.0, 2.1), 0.05), "at (1, 0)");
  EXPECT_NONFATAL_FAILURE(EXPECT_EIGEN_NEAR(Eigen::Vector2d(1.0, std::nan("")), Eigen::Vector2d(1.0, std::nan("")), 1.0),
                          "at (1, 0)");
}

TEST(Growth, CasesCoverRootsLeftAndRightLeavesAndFixedNodes) {
  int roots = 0, lefts = 0, rights = 0, fixed = 0;
  for (const Grown& c : cases()) {
    if (parent_index(c) < 0) ++roots;
    else if (leaf_was_left(c)) ++lefts;
    else ++rights;
    if (!node(c.before, c.leaf)->fn.learnable()) ++fixed;
  }
  EXPECT_GE(roots, 30);
  EXPECT_GE(lefts, 100);
  EXPECT_GE(rights, 100);
  EXPECT_GE(fixed, 30);
}

TEST(Growth, PolicyIsUnchangedBitForBit) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    Tree before = c.before;
    Tree after = c.after;
    Rng rng(std::hash<std::string>{}(c.name));
    const testing::RowMajorMatrix obs = random_observations(rng, 300, before.inputs());
    ASSERT_EIGEN_EQ(activate_rows(after, obs), activate_rows(before, obs));
  }
}

TEST(Growth, ObservationsReachTheSameLeafAtItsNewIndex) {
  int reached_grown_leaf = 0;
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    const bool at_root = parent_index(c) < 0;
    Rng rng(std::hash<std::string>{}(c.name));
    for (int k = 0; k < 300; ++k) {
      const Eigen::VectorXd obs = random_observation(rng, c.before.inputs());
      const int old_leaf = c.before.leaf_index(obs);
      const int new_leaf = c.after.leaf_index(obs);
      if (old_leaf != c.leaf) {
        ASSERT_EQ(new_leaf, shifted(c, old_leaf));
      } else if (at_root) {
        ASSERT_TRUE(new_leaf == 1 || new_leaf == 2) << new_leaf;
      } else {
        // P repeats the split that already sent the observation to L's side.
        ASSERT_EQ(new_leaf, new_leaf_index(c));
        ++reached_grown_leaf;
      }
    }
  }
  EXPECT_GT(reached_grown_leaf, 10000) << "too few observations reach the grown leaf to test anything";
}

TEST(Growth, AddsExactlyTwoNodesAndOneLeaf) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    EXPECT_EQ(c.after.num_nodes(), c.before.num_nodes() + 2);
    EXPECT_EQ(c.after.num_leaves(), c.before.num_leaves() + 1);
    EXPECT_EQ(c.after.inputs(), c.before.inputs());
    EXPECT_EQ(c.after.outputs(), c.before.outputs());
    EXPECT_GE(c.after.depth(), c.before.depth());
    EXPECT_LE(c.after.depth(), c.before.depth() + 1);
  }
}

TEST(Growth, SubtreeCountsAndParentPointersMatchARecount) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    expect_consistent(c.before);
    expect_consistent(c.after);
  }
}

TEST(Growth, NewNodesHoldTheRightFunctions) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    const Node* p = node(c.after, c.leaf);
    const Node* old_leaf = node(c.before, c.leaf);
    ASSERT_FALSE(p->is_leaf());
    const int q = parent_index(c);  // before L in pre-order, so at the same index after growth
    EXPECT_EQ(p->parent, q < 0 ? nullptr : node(c.after, q));
    EXPECT_EQ((leaf_was_left(c) ? p->left : p->right).get(), node(c.after, new_leaf_index(c)));
    EXPECT_TRUE(same_function(node(c.after, new_leaf_index(c))->fn, old_leaf->fn));
    EXPECT_TRUE(same_function(node(c.after, copy_index(c))->fn, old_leaf->fn));

    if (q >= 0) {
      EXPECT_TRUE(same_function(p->fn, node(c.before, q)->fn));
    } else {
      EXPECT_EQ(p->fn.kind(), FunctionKind::linear);
      EXPECT_EQ(p->fn.outputs(), 1);
      EXPECT_TRUE(p->fn.learnable());
      EXPECT_FALSE(p->fn.range().has_value());
      for (double w : p->fn.weights()) {
        EXPECT_GE(w, -1.0);
        EXPECT_LE(w, 1.0);
      }
    }
  }
}

TEST(Growth, EveryOtherNodeIsUntouched) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    for (int j = 0; j < c.before.num_nodes(); ++j) {
      if (j == c.leaf) continue;
      EXPECT_TRUE(same_function(node(c.after, shifted(c, j))->fn, node(c.before, j)->fn)) << "old node " << j;
    }
  }
}

TEST(Growth, ActivationCountsCarryOver) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::vector<std::uint64_t> old = c.before.activation_counts();
    const auto i = static_cast<std::size_t>(c.leaf);
    const int q = parent_index(c);
    // P takes over its parent's count (L's own when L was the root), L keeps
    // its count, L' starts at zero.
    std::vector<std::uint64_t> expected(old.begin(), old.begin() + c.leaf);
    expected.push_back(q < 0 ? old[i] : old[static_cast<std::size_t>(q)]);
    if (leaf_was_left(c)) expected.insert(expected.end(), {old[i], 0});
    else expected.insert(expected.end(), {0, old[i]});
    expected.insert(expected.end(), old.begin() + c.leaf + 1, old.end());
    EXPECT_EQ(c.after.activation_counts(), expected);
  }
}

TEST(Growth, CasesHaveDistinctActivationCounts) {
  // Otherwise ActivationCountsCarryOver could not tell nodes apart.
  int distinct = 0;
  for (const Grown& c : cases()) {
    const std::vector<std::uint64_t> counts = c.before.activation_counts();
    if (std::set<std::uint64_t>(counts.begin(), counts.end()).size() == counts.size() && counts[0] > 0) ++distinct;
  }
  EXPECT_GT(distinct, static_cast<int>(cases().size()) / 3);
}

TEST(Growth, MapHasOneEntryPerNewWeight) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    ASSERT_EQ(static_cast<int>(c.map.size()), c.after.num_weights());
    for (std::int64_t source : c.map) {
      EXPECT_GE(source, -1);
      EXPECT_LT(source, c.before.num_weights());
    }
  }
}

TEST(Growth, MappedWeightsEqualTheirSources) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    const Eigen::VectorXd old_w = c.before.get_weights();
    const Eigen::VectorXd new_w = c.after.get_weights();
    ASSERT_EQ(static_cast<Eigen::Index>(c.map.size()), new_w.size());
    Eigen::VectorXd mapped = new_w;
    for (std::size_t k = 0; k < c.map.size(); ++k)
      if (c.map[k] >= 0) mapped[static_cast<Eigen::Index>(k)] = old_w[c.map[k]];
    EXPECT_EIGEN_EQ(new_w, mapped);
  }
}

TEST(Growth, MapFreshEntriesOnlyForANewRootSplit) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    const auto fresh = static_cast<std::size_t>(c.before.num_nodes() == 1 ? c.before.inputs() + 1 : 0);
    ASSERT_GE(c.map.size(), fresh);
    for (std::size_t k = 0; k < c.map.size(); ++k) {
      if (k < fresh) {
        EXPECT_EQ(c.map[k], -1) << "index " << k;
      } else {
        EXPECT_GE(c.map[k], 0) << "index " << k;
      }
    }
  }
}

TEST(Growth, MapUsesEveryOldWeightOnceAndTheCopiedOnesTwice) {
  for (const Grown& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::vector<int> offsets = weight_offsets(c.before);
    // L is copied into L', and L's parent (if any) into P.
    const auto is_copied = [&](std::int64_t w) {
      for (int index : {c.leaf, parent_index(c)}) {
        if (index < 0) continue;
        const int begin = offsets[static_cast<std::size_t>(index)];
        if (begin <= w && w < begin + node(c.before, index)->fn.num_learnable()) return true;
      }
      return false;
    };
    for (std::int64_t w = 0; w < c.before.num_weights(); ++w) {
      const auto uses = std::count(c.map.begin(), c.map.end(), w);
      EXPECT_EQ(uses, is_copied(w) ? 2 : 1) << "old weight " << w;
    }
  }
}

TEST(Growth, RepeatedGrowthKeepsThePolicyAndComposedMapsHold) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    SCOPED_TRACE(seed);
    Tree original = random_case_tree(seed, 1);
    const Eigen::VectorXd original_w = original.get_weights();
    Rng obs_rng(seed);
    const testing::RowMajorMatrix obs = random_observations(obs_rng, 200, original.inputs());
    const Eigen::MatrixXd expected = activate_rows(original, obs);

    Tree tree = original;
    GrowthMap composed(static_cast<std::size_t>(tree.num_weights()));
    for (std::size_t k = 0; k < composed.size(); ++k) composed[k] = static_cast<std::int64_t>(k);
    Rng rng(seed + 99);
    while (tree.num_nodes() < 31) {
      const GrowthMap map = tree.add_node(rng, seed % 2 ? GrowthStrategy::random : GrowthStrategy::most_activated);
      GrowthMap next(map.size());
      for (std::size_t k = 0; k < map.size(); ++k) next[k] = map[k] < 0 ? -1 : composed[static_cast<std::size_t>(map[k])];
      composed = std::move(next);
      ASSERT_EIGEN_EQ(activate_rows(tree, obs), expected) << "at " << tree.num_nodes() << " nodes";
    }
    const Eigen::VectorXd w = tree.get_weights();
    Eigen::VectorXd mapped = w;
    for (std::size_t k = 0; k < composed.size(); ++k)
      if (composed[k] >= 0) mapped[static_cast<Eigen::Index>(k)] = original_w[composed[k]];
    EXPECT_EIGEN_EQ(w, mapped);
  }
}

TEST(Growth, SameTreeAndSeedGrowTheSameWay) {
  const Tree before = random_case_tree(3, 21);
  std::set<std::string> outcomes;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Tree a = before, b = before;
    Rng ra(seed), rb(seed);
    EXPECT_EQ(a.add_node(ra), b.add_node(rb));
    EXPECT_EQ(a.to_spec(), b.to_spec());
    outcomes.insert(std::to_string(a.activation_counts().size()) + ":" + std::to_string(a.most_activated_leaf()) +
                    ":" + std::to_string(a.depth()) + ":" + std::to_string(a.get_weights().sum()));
  }
  EXPECT_GT(outcomes.size(), 1u) << "the seed should matter";
}

TEST(Growth, GrowingACopyLeavesTheOriginalAlone) {
  const Tree original = random_case_tree(5, 15);
  const Value spec = original.to_spec();
  Tree copy = original;
  Rng rng(0);
  copy.add_node(rng);
  EXPECT_EQ(original.to_spec(), spec);
  EXPECT_EQ(original.num_nodes() + 2, copy.num_nodes());
}

// Leaf counts 5, 9, 9, 3 under splits counted far higher.
//   0 (100): 1 (50): 2 [5], 3 [9];  4 (60): 5 [9], 6 [3]
Value counted_spec() {
  const auto leaf = [](double value, int count) {
    return testing::with(constant_leaf(1, {value}), "activations", count);
  };
  const auto split = [](Value left, Value right, int count) {
    return testing::with(split_spec({1, 0}, std::move(left), std::move(right)), "activations", count);
  };
  return split(split(leaf(1, 5), leaf(2, 9), 50), split(leaf(3, 9), leaf(4, 3), 60), 100);
}

TEST(Growth, MostActivatedPicksTheFirstLeafWithTheLargestCount) {
  EXPECT_EQ(Tree::from_spec(counted_spec()).most_activated_leaf(), 3);
}

TEST(Growth, MostActivatedWithNoCountsPicksTheFirstLeaf) {
  Tree tree = Tree::from_spec(counted_spec());
  tree.reset_activation_counts();
  EXPECT_EQ(tree.most_activated_leaf(), 2);
  EXPECT_EQ(Tree(2, 1, FunctionKind::constant, FunctionKind::linear, 0).most_activated_leaf(), 0);
}

TEST(Growth, MostActivatedAgreesWithABruteForceSearch) {
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const Tree tree = random_case_tree(seed, 31);
    const std::vector<const Node*> nodes = tree.nodes_preorder();
    int best = -1;
    for (int i = 0; i < tree.num_nodes(); ++i)
      if (nodes[i]->is_leaf() && (best < 0 || nodes[i]->fn.activations() > nodes[best]->fn.activations())) best = i;
    EXPECT_EQ(tree.most_activated_leaf(), best) << seed;
  }
}

TEST(Growth, MostActivatedStrategyGrowsAtThatLeaf) {
  Tree tree = Tree::from_spec(counted_spec());
  Rng rng(0);
  tree.add_node(rng, GrowthStrategy::most_activated);
  // Leaf 3 is a right child, so it stays on the right of P and L' goes left.
  EXPECT_EQ(tree.activation_counts(), (std::vector<std::uint64_t>{100, 50, 5, 50, 0, 9, 60, 9, 3}));
  EXPECT_FALSE(tree.nodes_preorder()[3]->is_leaf());
}

TEST(Growth, RandomWalkGoesLeftWhenTheDrawIsAtLeastOneHalf) {
  //   0: 1: 2, 3;  4
  const Tree tree = Tree::from_spec(
      split_spec({1, 0}, split_spec({1, 0}, constant_leaf(1, {1}), constant_leaf(1, {2})), constant_leaf(1, {3})));
  std::set<int> seen;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    Rng draws(seed);
    const bool left = draws.uniform01() >= 0.5;
    const int expected = !left ? 4 : draws.uniform01() >= 0.5 ? 2 : 3;
    Rng rng(seed);
    EXPECT_EQ(tree.pick_random_leaf(rng), expected) << seed;
    seen.insert(expected);
  }
  EXPECT_EQ(seen, (std::set<int>{2, 3, 4}));
}

TEST(Growth, PickRandomLeafIsDeterministicPerSeedAndReturnsALeaf) {
  for (std::uint64_t t = 0; t < 20; ++t) {
    const Tree tree = random_tree(t);
    const std::vector<const Node*> nodes = tree.nodes_preorder();
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      Rng a(seed), b(seed);
      const int leaf = tree.pick_random_leaf(a);
      EXPECT_EQ(tree.pick_random_leaf(b), leaf);
      ASSERT_GE(leaf, 0);
      ASSERT_LT(leaf, tree.num_nodes());
      EXPECT_TRUE(nodes[leaf]->is_leaf());
    }
  }
}

TEST(Growth, PickRandomLeafReachesEveryLeafForSomeSeed) {
  int trees = 0;
  for (std::uint64_t t = 0; trees < 15; ++t) {
    const Tree tree = random_tree(t, 31);
    if (tree.depth() > 6) continue;  // every leaf then has probability >= 1/64
    ++trees;
    std::set<int> leaves, reached;
    const std::vector<const Node*> nodes = tree.nodes_preorder();
    for (int i = 0; i < tree.num_nodes(); ++i)
      if (nodes[i]->is_leaf()) leaves.insert(i);
    for (std::uint64_t seed = 0; seed < 3000 && reached.size() < leaves.size(); ++seed) {
      Rng rng(seed);
      reached.insert(tree.pick_random_leaf(rng));
    }
    EXPECT_EQ(reached, leaves) << "tree seed " << t;
  }
}

TEST(Growth, AddNodeAtAnInternalNodeThrowsAndChangesNothing) {
  Tree tree = Tree::from_spec(counted_spec());
  const Value spec = tree.to_spec();
  Rng rng(0);
  for (int internal : {0, 1, 4}) EXPECT_THROW(tree.add_node_at(internal, rng), std::invalid_argument);
  EXPECT_THROW(tree.add_node_at(-1, rng), std::out_of_range);
  EXPECT_THROW(tree.add_node_at(7, rng), std::out_of_range);
  EXPECT_EQ(tree.to_spec(), spec);
}

Value fixed_leaves_spec() {
  const auto fixed = [](double value) { return testing::with(constant_leaf(2, {value, -value}), "learnable", false); };
  return split_spec({1, -1, 0}, fixed(1), split_spec({0, 1, 0.5}, fixed(2), fixed(3)));
}

TEST(Growth, CopiesOfFixedLeavesAreFixedAndTheMapStillHolds) {
  const Tree before = Tree::from_spec(fixed_leaves_spec());
  ASSERT_EQ(before.num_weights(), 6);
  for (int leaf : {1, 3, 4}) {
    SCOPED_TRACE(leaf);
    const Grown c = grow(before, leaf, 0, "fixed leaf");
    EXPECT_FALSE(node(c.after, copy_index(c))->fn.learnable());
    EXPECT_FALSE(node(c.after, new_leaf_index(c))->fn.learnable());
    // Only the copied split adds learnable weights.
    EXPECT_EQ(c.after.num_weights(), 9);
    const Eigen::VectorXd old_w = c.before.get_weights();
    const Eigen::VectorXd new_w = c.after.get_weights();
    ASSERT_EQ(static_cast<Eigen::Index>(c.map.size()), new_w.size());
    for (std::size_t k = 0; k < c.map.size(); ++k) {
      ASSERT_GE(c.map[k], 0);
      EXPECT_EQ(new_w[static_cast<Eigen::Index>(k)], old_w[c.map[k]]);
    }
  }
}

TEST(Growth, AFixedRootLeafGetsALearnableFreshSplit) {
  const Value spec = testing::with(constant_leaf(3, {1, 2}), "learnable", false);
  Tree tree = Tree::from_spec(spec);
  ASSERT_EQ(tree.num_weights(), 0);
  Rng rng(1);
  const GrowthMap map = tree.add_node(rng);
  EXPECT_EQ(map, GrowthMap(4, -1));
  EXPECT_EQ(tree.num_weights(), 4);
  EXPECT_TRUE(tree.root().fn.learnable());
  EXPECT_FALSE(tree.root().left->fn.learnable());
  EXPECT_FALSE(tree.root().right->fn.learnable());
}

}  // namespace
}  // namespace treevo

namespace treevo {
namespace {

// Growth keeps a tree within what every reader accepts, so whatever training
// grows can be saved and read back.
TEST(Growth, RefusesToGrowPastTheDepthLimit) {
  Value spec = Value::Object{{"function", "constant"}, {"inputs", 1}, {"outputs", 1}, {"weights", Value::Array{0.0}}};
  const auto leaf = [] {
    return Value::Object{{"function", "constant"}, {"inputs", 1}, {"outputs", 1}, {"weights", Value::Array{1.0}}};
  };
  for (int i = 0; i < kMaxTreeDepth; ++i)
    spec = Value::Object{{"function", "linear"}, {"inputs", 1},  {"outputs", 1},
                         {"weights", Value::Array{1.0, 0.0}},   {"left", spec}, {"right", leaf()}};
  Tree tree = Tree::from_spec(spec);
  ASSERT_EQ(tree.depth(), kMaxTreeDepth);
  Rng rng(0);
  // Pre-order index kMaxTreeDepth is the deepest leaf (all the way left); 2 is
  // the right leaf of the second split, one level down.
  try {
    tree.add_node_at(kMaxTreeDepth, rng);
    FAIL() << "grew past the depth limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cannot grow at node 256: the tree would be 257 levels deep, at most 256 are allowed");
  }
  EXPECT_EQ(tree.num_nodes(), 2 * kMaxTreeDepth + 1);  // unchanged
  const int before = tree.num_nodes();
  tree.add_node_at(tree.num_nodes() - 1, rng);  // the root's right leaf, at depth 1
  EXPECT_EQ(tree.num_nodes(), before + 2);
}

}  // namespace
}  // namespace treevo
