// Axis-aligned splits: x[feature] >= threshold, one feature drawn when the split
// is made and one learned weight; growth, the policy file (version 2), the
// observation fold and the rules, each as for linear splits.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "eigen_assertions.hpp"
#include "random_trees.hpp"
#include "spec_builders.hpp"
#include "treevo/policy.hpp"
#include "treevo/render.hpp"
#include "treevo/spec_reader.hpp"
#include "treevo/tree.hpp"

namespace treevo {
namespace {

using testing::activate_rows;
using testing::constant_leaf;
using testing::random_observations;

Value axis_split(int inputs, int feature, double threshold, Value left, Value right) {
  Value node = testing::node_spec("axis", inputs, 1, {threshold});
  node.as_object().emplace_back("feature", feature);
  node.as_object().emplace_back("left", std::move(left));
  node.as_object().emplace_back("right", std::move(right));
  return node;
}

Tree grown_axis_tree(int inputs, FunctionKind leaf, int nodes, std::uint64_t seed) {
  Rng rng(seed);
  Tree tree(inputs, 2, leaf, FunctionKind::axis, rng.next());
  while (tree.num_nodes() < nodes) tree.add_node(rng);
  return tree;
}

TEST(AxisFunction, IsTheFeatureMinusTheThreshold) {
  Function fn(FunctionKind::axis, 3, 1);
  EXPECT_EQ(fn.num_weights(), 1);
  fn.set_feature(2);
  const std::vector<double> threshold{0.25};
  fn.set_weights(threshold);
  const Eigen::Vector3d x(9.0, -9.0, 1.0);
  EXPECT_EQ(fn.first_output(x), 0.75);
  Eigen::VectorXd out(1);
  fn.evaluate(x, out);
  EXPECT_EQ(out[0], 0.75);
}

TEST(AxisFunction, RejectsAFeatureOutsideTheInputsAndMoreThanOneOutput) {
  Function fn(FunctionKind::axis, 3, 1);
  EXPECT_THROW(fn.set_feature(3), std::invalid_argument);
  EXPECT_THROW(fn.set_feature(-1), std::invalid_argument);
  EXPECT_THROW(Function(FunctionKind::axis, 3, 2), std::invalid_argument);
  Function linear(FunctionKind::linear, 3, 1);
  EXPECT_THROW(linear.set_feature(0), std::invalid_argument);
}

TEST(AxisTree, AnAxisLeafIsRefused) {
  EXPECT_THROW(Tree(3, 1, FunctionKind::axis, FunctionKind::axis, 0), std::invalid_argument);
}

TEST(AxisTree, GrowthKeepsThePolicyBitForBitAndMakesOnlyAxisSplits) {
  std::set<int> features;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    for (FunctionKind leaf : {FunctionKind::constant, FunctionKind::linear, FunctionKind::perceptron}) {
      Rng rng(seed * 7 + 1);
      Tree tree(5, 2, leaf, FunctionKind::axis, seed);
      const testing::RowMajorMatrix obs = random_observations(rng, 200, 5);
      for (int g = 0; g < 4; ++g) {
        Tree before = tree;
        const GrowthMap map = tree.add_node(rng);
        ASSERT_EIGEN_EQ(activate_rows(tree, obs), activate_rows(before, obs));
        // Every new index maps to a kept or copied weight, except one: the new split's threshold.
        int fresh = 0;
        for (std::int64_t source : map) fresh += source < 0;
        EXPECT_EQ(fresh, 1);
      }
      for (const Node* n : tree.nodes_preorder()) {
        if (n->is_leaf()) continue;
        EXPECT_EQ(n->fn.kind(), FunctionKind::axis);
        EXPECT_EQ(n->fn.num_weights(), 1);
        features.insert(n->fn.feature());
      }
    }
  }
  EXPECT_EQ(features, (std::set<int>{0, 1, 2, 3, 4}));  // every feature gets drawn
}

TEST(AxisTree, ActivationGoesLeftWhereTheFeatureReachesTheThreshold) {
  Tree tree = Tree::from_spec(axis_split(3, 1, 0.5, constant_leaf(3, {1}), constant_leaf(3, {2})));
  EXPECT_EQ(tree.activate(Eigen::Vector3d(0, 0.5, 0))[0], 1.0);  // exactly the threshold: left
  EXPECT_EQ(tree.activate(Eigen::Vector3d(9, 0.4, 9))[0], 2.0);
  EXPECT_EQ(tree.split_kind(), FunctionKind::axis);  // a tree read keeps its root's kind
}

TEST(AxisTree, SpecRoundTripsWithTheFeature) {
  const Tree tree = grown_axis_tree(4, FunctionKind::linear, 7, 3);
  const Value spec = tree.to_spec();
  ASSERT_NE(spec.find("feature"), nullptr);
  EXPECT_EQ(Tree::from_spec(spec).to_spec(), spec);
}

TEST(AxisTree, ReadingChecksTheFeature) {
  Value spec = axis_split(3, 3, 0.5, constant_leaf(3, {1}), constant_leaf(3, {2}));
  try {
    Tree::from_spec(spec);
    ADD_FAILURE() << "accepted feature 3 of 3 inputs";
  } catch (const SpecError& e) {
    EXPECT_STREQ(e.what(), "tree.feature: expected an integer in [0, 2], got 3");
  }
}

TEST(AxisPolicy, IsVersion2AndAPolicyWithoutAxisSplitsStaysVersion1) {
  const auto space = ActionSpace::discrete(2);
  const Policy axis(std::make_shared<Tree>(grown_axis_tree(4, FunctionKind::constant, 3, 1)), space);
  const Policy linear(std::make_shared<Tree>(4, 2, FunctionKind::constant, FunctionKind::axis, 1), space);
  EXPECT_EQ(axis.to_spec().find("version")->as_int(), 2);
  EXPECT_EQ(linear.to_spec().find("version")->as_int(), 1);  // one leaf: no axis split yet
  Value old = axis.to_spec();
  testing::field(old, "version") = Value(1);
  try {
    Policy::from_spec(old);
    ADD_FAILURE() << "a version 1 file with an axis split was read";
  } catch (const SpecError& e) {
    EXPECT_STREQ(e.what(), "version: axis splits need version 2, got 1");
  }
  EXPECT_EQ(Policy::from_spec(axis.to_spec()).to_spec(), axis.to_spec());
}

TEST(AxisFold, InputScalingFoldsIntoTheThreshold) {
  Tree tree = grown_axis_tree(4, FunctionKind::linear, 9, 5);
  const std::vector<double> shift{0.5, -1.0, 2.0, 0.0}, scale{2.0, 0.25, 1.0, 4.0};
  std::vector<double> folded(tree.num_weights());
  const Eigen::VectorXd weights = tree.get_weights();
  std::copy(weights.begin(), weights.end(), folded.begin());
  tree.fold_input_scaling(folded, shift, scale);
  Tree plain = tree;
  plain.set_weights(folded);
  Rng rng(11);
  for (int i = 0; i < 300; ++i) {
    const Eigen::VectorXd x = testing::random_observation(rng, 4);
    Eigen::VectorXd z(4);
    for (int k = 0; k < 4; ++k) z[k] = (x[k] - shift[k]) * scale[k];
    EXPECT_EQ(plain.leaf_index(x), tree.leaf_index(z));
  }
}

TEST(AxisFold, AnInputReadAsZeroMakesTheSplitConstant) {
  Tree tree = Tree::from_spec(axis_split(2, 0, -0.5, constant_leaf(2, {1}), constant_leaf(2, {2})));
  const std::vector<double> shift{3.0, 0.0}, scale{0.0, 1.0};
  std::vector<double> w{-0.5, 1.0, 2.0};  // threshold, then the two leaves' constants
  tree.fold_input_scaling(w, shift, scale);
  EXPECT_EQ(w[0], -std::numeric_limits<double>::max());  // 0 - (-0.5) >= 0: always left
  std::vector<double> v{0.5, 1.0, 2.0};
  tree.fold_input_scaling(v, shift, scale);
  EXPECT_EQ(v[0], std::numeric_limits<double>::max());  // always right
  tree.set_weights(v);
  EXPECT_EQ(tree.activate(Eigen::Vector2d(1e300, 0))[0], 2.0);
}

TEST(AxisRender, RulesAndDotSayFeatureAndThreshold) {
  const Tree tree = Tree::from_spec(axis_split(3, 2, 0.5, constant_leaf(3, {1}), constant_leaf(3, {2})));
  EXPECT_EQ(to_rules(tree), "if x2 >= 0.5:\n    return [1]\nelse:\n    return [2]\n");
  EXPECT_NE(to_dot(tree).find("label=\"x2 >= 0.5\""), std::string::npos) << to_dot(tree);
}

TEST(AxisRoles, TheThresholdIsABias) {
  const Tree tree = Tree::from_spec(axis_split(3, 2, 0.5, constant_leaf(3, {1}), constant_leaf(3, {2})));
  EXPECT_EQ(tree.weight_roles(), (std::vector<Tree::WeightRole>{Tree::WeightRole::bias, Tree::WeightRole::constant,
                                                                Tree::WeightRole::constant}));
}

TEST(AxisFeatures, NameTheFeatureOfEachThresholdAndNothingElse) {
  const Tree tree = Tree::from_spec(testing::split_spec(
      {1, 2, 3, 0.5}, axis_split(3, 1, 0.25, constant_leaf(3, {1}), constant_leaf(3, {2})), constant_leaf(3, {3})));
  EXPECT_EQ(tree.axis_features(), (std::vector<int>{-1, -1, -1, -1, 1, -1, -1, -1}));
}

}  // namespace
}  // namespace treevo
