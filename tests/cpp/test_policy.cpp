#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "eigen_assertions.hpp"
#include "random_trees.hpp"
#include "spec_builders.hpp"
#include "treevo/policy.hpp"

namespace treevo {
namespace {

using testing::constant_leaf;
using testing::random_observation;
using testing::split_spec;

// x0 >= 0 ? [0.1, 0.9, 0.9] : [0.8, 0.2, 0.3]
std::shared_ptr<Tree> three_output_tree() {
  return std::make_shared<Tree>(Tree::from_spec(
      split_spec({1, 0, 0}, constant_leaf(2, {0.1, 0.9, 0.9}), constant_leaf(2, {0.8, 0.2, 0.3}))));
}

// x0 >= 0 ? [0.25, 2.0] : [-1.0, 0.5]
std::shared_ptr<Tree> two_output_tree() {
  return std::make_shared<Tree>(
      Tree::from_spec(split_spec({1, 0, 0}, constant_leaf(2, {0.25, 2.0}), constant_leaf(2, {-1.0, 0.5}))));
}

TEST(Policy, RejectsATreeThatDoesNotFitTheSpace) {
  EXPECT_THROW(Policy(three_output_tree(), ActionSpace::discrete(2)), std::invalid_argument);
  EXPECT_THROW(Policy(three_output_tree(), ActionSpace::discrete(4)), std::invalid_argument);
  EXPECT_THROW(Policy(three_output_tree(), ActionSpace::box({0, 0}, {1, 1})), std::invalid_argument);
  EXPECT_NO_THROW(Policy(three_output_tree(), ActionSpace::box({0, 0, 0}, {1, 1, 1})));
}

TEST(Policy, RejectsAMissingTree) {
  EXPECT_THROW(Policy(nullptr, ActionSpace::discrete(2)), std::invalid_argument);
}

TEST(Policy, ActDiscreteTakesTheArgmaxOfTheReachedLeaf) {
  Policy policy(three_output_tree(), ActionSpace::discrete(3, 5));
  const double right[] = {-1.0, 0.0};
  const double left[] = {2.0, 0.0};
  EXPECT_EQ(policy.act_discrete(left), 6);  // tie between 1 and 2: the first
  EXPECT_EQ(policy.act_discrete(right), 5);
  const float left_f[] = {0.0f, -3.0f};  // exactly 0 goes left
  EXPECT_EQ(policy.act_discrete(left_f), 6);
}

TEST(Policy, ActBoxClipsAndRescales) {
  Policy policy(two_output_tree(), ActionSpace::box({-1, 0}, {1, 10}));
  double action[2];
  const double left[] = {1.0, 0.0};
  policy.act_box(left, action);
  EXPECT_EQ(action[0], -0.5);
  EXPECT_EQ(action[1], 10.0);
  const float right[] = {-1.0f, 0.0f};
  policy.act_box(right, action);
  EXPECT_EQ(action[0], -1.0);
  EXPECT_EQ(action[1], 5.0);
}

TEST(Policy, ActionsAreTheDecodedTreeOutputs) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    SCOPED_TRACE(seed);
    auto tree = std::make_shared<Tree>(testing::random_tree(seed));
    Tree reference = *tree;
    const int n = tree->outputs();
    const ActionSpace discrete = ActionSpace::discrete(n, 3);
    const ActionSpace box = ActionSpace::box(std::vector<double>(static_cast<std::size_t>(n), -2.0),
                                             std::vector<double>(static_cast<std::size_t>(n), 3.0));
    Policy d(tree, discrete);
    Policy b(tree, box);
    Rng rng(seed);
    std::vector<double> action(static_cast<std::size_t>(n)), expected(static_cast<std::size_t>(n));
    for (int i = 0; i < 20; ++i) {
      const Eigen::VectorXd obs = random_observation(rng, tree->inputs());
      const Eigen::VectorXd out = reference.activate(obs);
      EXPECT_EQ(d.act_discrete(obs.data()), discrete.decode_discrete(out));
      b.act_box(obs.data(), action.data());
      box.decode_box(out, expected.data());
      EXPECT_EQ(action, expected);
    }
  }
}

TEST(Policy, SharesItsTree) {
  auto tree = three_output_tree();
  Policy policy(tree, ActionSpace::discrete(3));
  EXPECT_EQ(&policy.tree(), tree.get());
  EXPECT_EQ(policy.shared_tree(), tree);
  const double obs[] = {1.0, 1.0};
  policy.act_discrete(obs);
  EXPECT_EQ(tree->activation_counts(), (std::vector<std::uint64_t>{1, 1, 0}));
}

TEST(Policy, ToSpecWritesThePolicyFile) {
  const Policy policy(three_output_tree(), ActionSpace::discrete(3), "Acrobot-v1");
  const Value spec = policy.to_spec();
  EXPECT_EQ(*spec.find("format"), Value("treevo-policy"));
  EXPECT_EQ(*spec.find("version"), Value(1));
  EXPECT_EQ(*spec.find("observation_dim"), Value(2));
  EXPECT_EQ(*spec.find("action_space"), ActionSpace::discrete(3).to_spec());
  EXPECT_EQ(*spec.find("env_id"), Value("Acrobot-v1"));
  EXPECT_EQ(*spec.find("tree"), policy.tree().to_spec());
  EXPECT_EQ(spec.as_object().size(), 6u);
  EXPECT_TRUE(Policy(three_output_tree(), ActionSpace::discrete(3)).to_spec().find("env_id")->is_null());
}

TEST(Policy, SpecRoundTrip) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    SCOPED_TRACE(seed);
    auto tree = std::make_shared<Tree>(testing::with_random_flags(testing::random_tree(seed), seed));
    const int n = tree->outputs();
    const ActionSpace space =
        seed % 2 ? ActionSpace::discrete(n, static_cast<std::int64_t>(seed))
                 : ActionSpace::box(std::vector<double>(static_cast<std::size_t>(n), -1.5),
                                    std::vector<double>(static_cast<std::size_t>(n), 0.5));
    const std::optional<std::string> env_id = seed % 3 ? std::optional<std::string>("Pendulum-v1") : std::nullopt;
    const Policy policy(tree, space, env_id);
    const Policy back = Policy::from_spec(policy.to_spec());
    EXPECT_EQ(back.to_spec(), policy.to_spec());
    EXPECT_EQ(back.action_space(), space);
    EXPECT_EQ(back.env_id(), env_id);
    EXPECT_EIGEN_EQ(back.tree().get_weights(), tree->get_weights());
    EXPECT_EQ(back.tree().activation_counts(), tree->activation_counts());
  }
}

TEST(Policy, LoadedPolicyActsLikeTheOriginal) {
  auto tree = std::make_shared<Tree>(testing::random_tree(77));
  Policy policy(tree, ActionSpace::discrete(tree->outputs()));
  Policy back = Policy::from_spec(policy.to_spec());
  Rng rng(77);
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd obs = random_observation(rng, tree->inputs());
    EXPECT_EQ(back.act_discrete(obs.data()), policy.act_discrete(obs.data()));
  }
}

}  // namespace
}  // namespace treevo
