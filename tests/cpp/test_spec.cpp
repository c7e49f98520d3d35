// Reading specs: what is valid round-trips exactly, and everything else is a
// SpecError whose message names the offending field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "eigen_assertions.hpp"
#include "random_trees.hpp"
#include "spec_builders.hpp"
#include "treevo/action_space.hpp"
#include "treevo/policy.hpp"
#include "treevo/spec_reader.hpp"
#include "treevo/tree.hpp"

namespace treevo {
namespace {

using testing::at;
using testing::constant_leaf;
using testing::erase;
using testing::node_spec;
using testing::split_spec;
using testing::to_eigen;
using testing::with;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The message of the SpecError `read` throws, or a failure when it throws nothing else.
template <class Read>
::testing::AssertionResult throws_spec_error(Read read, const std::string& expected) {
  try {
    read();
  } catch (const SpecError& e) {
    const std::string message = e.what();
    if (message.find(expected) == std::string::npos)
      return ::testing::AssertionFailure() << "the message \"" << message << "\" does not contain \"" << expected
                                           << "\"";
    return ::testing::AssertionSuccess() << message;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw something other than SpecError: " << e.what();
  }
  return ::testing::AssertionFailure() << "accepted the spec";
}

::testing::AssertionResult tree_rejects(const Value& spec, const std::string& expected) {
  return throws_spec_error([&] { (void)Tree::from_spec(spec); }, expected);
}

::testing::AssertionResult space_rejects(const Value& spec, const std::string& expected) {
  return throws_spec_error([&] { (void)ActionSpace::from_spec(spec); }, expected);
}

::testing::AssertionResult policy_rejects(const Value& spec, const std::string& expected) {
  return throws_spec_error([&] { (void)Policy::from_spec(spec); }, expected);
}

// tree: split on 2 inputs
//   left:  linear leaf, 2 outputs
//   right: split
//     left:  perceptron leaf, 2 outputs
//     right: constant leaf, 2 outputs
Value valid_tree() {
  return split_spec({1, -1, 0.5}, node_spec("linear", 2, 2, {1, 2, 3, 4, 5, 6}),
                    split_spec({0, 1, -0.25}, node_spec("perceptron", 2, 2, {-1, -2, -3, -4, -5, -6}),
                               constant_leaf(2, {0.25, 0.75})));
}

Value valid_policy() {
  return Value::Object{{"format", "treevo-policy"},
                       {"version", 1},
                       {"observation_dim", 2},
                       {"action_space", Value::Object{{"type", "discrete"}, {"n", 2}}},
                       {"env_id", "CartPole-v1"},
                       {"tree", valid_tree()}};
}

Value discrete_space() { return Value::Object{{"type", "discrete"}, {"n", 3}}; }

Value box_space() {
  return Value::Object{{"type", "box"}, {"low", Value::Array{-1.0, 0.0}}, {"high", Value::Array{1.0, 10.0}}};
}

void expect_same_nodes(const Tree& a, const Tree& b) {
  const std::vector<const Node*> x = a.nodes_preorder();
  const std::vector<const Node*> y = b.nodes_preorder();
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    SCOPED_TRACE("node " + std::to_string(i));
    EXPECT_EQ(x[i]->fn.kind(), y[i]->fn.kind());
    EXPECT_EQ(x[i]->fn.inputs(), y[i]->fn.inputs());
    EXPECT_EQ(x[i]->fn.outputs(), y[i]->fn.outputs());
    EXPECT_EIGEN_EQ(to_eigen(x[i]->fn.weights()), to_eigen(y[i]->fn.weights()));
    EXPECT_EQ(x[i]->fn.learnable(), y[i]->fn.learnable());
    EXPECT_EQ(x[i]->fn.activations(), y[i]->fn.activations());
    EXPECT_EQ(x[i]->fn.range(), y[i]->fn.range());
    EXPECT_EQ(x[i]->is_leaf(), y[i]->is_leaf());
  }
}

// --- round trips -----------------------------------------------------------

TEST(TreeSpec, RoundTripIsExact) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    SCOPED_TRACE(seed);
    const Tree tree = testing::with_random_flags(testing::random_tree(seed), seed);
    const Value spec = tree.to_spec();
    const Tree back = Tree::from_spec(spec);
    expect_same_nodes(tree, back);
    EXPECT_EQ(back.to_spec(), spec);
    EXPECT_EQ(back.num_weights(), tree.num_weights());
  }
}

TEST(TreeSpec, RoundTripKeepsAwkwardDoublesBitForBit) {
  const std::vector<double> weights{-0.0, 0.1, 1e-310, std::numeric_limits<double>::max(), -1.0 / 3.0};
  const Tree tree = Tree::from_spec(node_spec("constant", 1, 5, weights));
  EXPECT_EIGEN_EQ(to_eigen(Tree::from_spec(tree.to_spec()).root().fn.weights()), to_eigen(weights));
}

TEST(TreeSpec, ToSpecWritesEveryField) {
  Value spec = valid_tree();
  at(spec, {"right", "left"}) = with(at(spec, {"right", "left"}), "range", Value::Array{0.25, 0.5});
  at(spec, {"left"}) = with(with(at(spec, {"left"}), "learnable", false), "activations", 12);
  const Value out = Tree::from_spec(spec).to_spec();
  const Value& left = *out.find("left");
  EXPECT_EQ(*left.find("function"), Value("linear"));
  EXPECT_EQ(*left.find("inputs"), Value(2));
  EXPECT_EQ(*left.find("outputs"), Value(2));
  EXPECT_EQ(*left.find("weights"), Value::numbers(std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(*left.find("learnable"), Value(false));
  EXPECT_EQ(*left.find("activations"), Value(12));
  EXPECT_EQ(left.find("range"), nullptr);
  EXPECT_EQ(left.find("left"), nullptr);
  EXPECT_EQ(*out.find("right")->find("left")->find("range"), Value::numbers(std::vector<double>{0.25, 0.5}));
}

TEST(TreeSpec, DefaultsForOptionalFields) {
  const Tree tree = Tree::from_spec(valid_tree());
  for (const Node* n : tree.nodes_preorder()) {
    EXPECT_TRUE(n->fn.learnable());
    EXPECT_EQ(n->fn.activations(), 0u);
    EXPECT_FALSE(n->fn.range().has_value());
  }
}

TEST(TreeSpec, NullOptionalFieldsMeanAbsent) {
  Value spec = constant_leaf(2, {1});
  spec = with(with(with(spec, "range", Value()), "learnable", Value()), "activations", Value());
  spec = with(with(spec, "left", Value()), "right", Value());
  const Tree tree = Tree::from_spec(spec);
  EXPECT_EQ(tree.num_nodes(), 1);
  EXPECT_TRUE(tree.root().fn.learnable());
  EXPECT_FALSE(tree.root().fn.range().has_value());
}

TEST(TreeSpec, IntegralDoublesAreIntegersAndIntegersAreNumbers) {
  Value spec = node_spec("linear", 2, 1, {});
  at(spec, {"inputs"}) = 2.0;
  at(spec, {"weights"}) = Value::Array{1, 2, 3};  // JSON integers
  const Tree tree = Tree::from_spec(spec);
  EXPECT_EQ(tree.inputs(), 2);
  EXPECT_EIGEN_EQ(tree.get_weights(), Eigen::Vector3d(1, 2, 3));
}

TEST(TreeSpec, ReadsARangeAndClampsWithIt) {
  Value spec = with(node_spec("linear", 1, 1, {1, 0}), "range", Value::Array{-0.5, 0.5});
  Tree tree = Tree::from_spec(spec);
  ASSERT_TRUE(tree.root().fn.range().has_value());
  EXPECT_EQ(*tree.root().fn.range(), (OutputRange{-0.5, 0.5}));
  EXPECT_EQ(tree.activate(Eigen::VectorXd::Constant(1, 3.0))[0], 0.5);
}

TEST(TreeSpec, AcceptsACustomPath) {
  Value spec = valid_tree();
  at(spec, {"left", "weights"}) = Value::Array{1, 2};
  EXPECT_TRUE(throws_spec_error([&] { (void)Tree::from_spec(spec, "policy.tree"); }, "policy.tree.left.weights"));
}

// --- Tree::from_spec errors ------------------------------------------------

TEST(TreeSpec, RejectsANonObject) {
  EXPECT_TRUE(tree_rejects(Value(3), "tree: expected an object"));
  EXPECT_TRUE(tree_rejects(Value(Value::Array{}), "tree: expected an object"));
  Value spec = valid_tree();
  at(spec, {"left"}) = "leaf";
  EXPECT_TRUE(tree_rejects(spec, "tree.left: expected an object"));
}

TEST(TreeSpec, RejectsMissingRequiredFields) {
  for (const char* key : {"function", "inputs", "outputs", "weights"}) {
    Value spec = valid_tree();
    erase(at(spec, {"right", "left"}), key);
    EXPECT_TRUE(tree_rejects(spec, "tree.right.left." + std::string(key) + ": required field is missing"));
  }
}

TEST(TreeSpec, RejectsUnknownFunctions) {
  Value spec = valid_tree();
  at(spec, {"left", "function"}) = "sigmoid";
  EXPECT_TRUE(tree_rejects(spec, "tree.left.function: expected one of"));
  at(spec, {"left", "function"}) = 3;
  EXPECT_TRUE(tree_rejects(spec, "tree.left.function: expected a string"));
}

TEST(TreeSpec, RejectsInternalNodesThatDoNotSplitLinearly) {
  for (const char* kind : {"perceptron", "constant"}) {
    Value spec = valid_tree();
    Value& right = at(spec, {"right"});
    at(right, {"function"}) = kind;
    if (std::string(kind) == "constant") at(right, {"weights"}) = Value::Array{0.5};
    EXPECT_TRUE(tree_rejects(spec, "tree.right.function: an internal node splits on a linear or axis function")) << kind;
  }
}

TEST(TreeSpec, RejectsInternalNodesWithMoreThanOneOutput) {
  Value spec = valid_tree();
  at(spec, {"outputs"}) = 2;
  at(spec, {"weights"}) = Value::Array{1, 2, 3, 4, 5, 6};
  EXPECT_TRUE(tree_rejects(spec, "tree.outputs: an internal node's split has 1 output"));
}

TEST(TreeSpec, RejectsANodeWithOnlyOneChild) {
  Value spec = valid_tree();
  erase(at(spec, {"right"}), "right");
  EXPECT_TRUE(tree_rejects(spec, "tree.right: a node has two children or none, this one has only \"left\""));
  spec = valid_tree();
  at(spec, {"right", "left"}) = Value();  // null is absent
  EXPECT_TRUE(tree_rejects(spec, "tree.right: a node has two children or none, this one has only \"right\""));
}

TEST(TreeSpec, RejectsLeavesWithDifferentOutputs) {
  Value spec = valid_tree();
  at(spec, {"right", "right"}) = constant_leaf(2, {1, 2, 3});
  EXPECT_TRUE(tree_rejects(spec, "tree.right.right.outputs: every leaf must have the same number of outputs (2)"));
}

TEST(TreeSpec, RejectsNodesWithOtherInputs) {
  Value spec = valid_tree();
  at(spec, {"right", "left"}) = node_spec("perceptron", 3, 2, {1, 2, 3, 4, 5, 6, 7, 8});
  EXPECT_TRUE(tree_rejects(spec, "tree.right.left.inputs: every node must take the tree's 2 inputs, got 3"));
}

TEST(TreeSpec, RejectsTheWrongNumberOfWeights) {
  Value spec = valid_tree();
  at(spec, {"left", "weights"}) = Value::Array{1, 2, 3, 4, 5};
  EXPECT_TRUE(tree_rejects(spec, "tree.left.weights: expected 6 numbers, got 5"));
  at(spec, {"left", "weights"}) = Value::Array{1, 2, 3, 4, 5, 6, 7};
  EXPECT_TRUE(tree_rejects(spec, "tree.left.weights: expected 6 numbers, got 7"));
}

TEST(TreeSpec, RejectsNonFiniteWeights) {
  for (double bad : {kNaN, kInf, -kInf}) {
    Value spec = valid_tree();
    at(spec, {"right", "right", "weights"}) = Value::Array{0.5, bad};
    EXPECT_TRUE(tree_rejects(spec, "tree.right.right.weights[1]: expected a finite number")) << bad;
  }
}

TEST(TreeSpec, RejectsWrongTypes) {
  const struct {
    std::vector<std::string_view> field;
    Value value;
    std::string expected;
  } cases[] = {
      {{"inputs"}, "2", "tree.inputs: expected an integer, got a string \"2\""},
      {{"inputs"}, 2.5, "tree.inputs: expected an integer"},
      {{"inputs"}, true, "tree.inputs: expected an integer"},
      {{"left", "outputs"}, Value(), "tree.left.outputs: required field is missing"},
      {{"left", "weights"}, 3, "tree.left.weights: expected an array of numbers"},
      {{"left", "weights"}, Value::Array{1, 2, "3", 4, 5, 6}, "tree.left.weights[2]: expected a number"},
      {{"left", "weights"}, Value::Array{1, 2, 3, 4, 5, Value()}, "tree.left.weights[5]: expected a number"},
      {{"left", "learnable"}, "yes", "tree.left.learnable: expected true or false"},
      {{"left", "learnable"}, 1, "tree.left.learnable: expected true or false"},
      {{"right", "activations"}, 1.5, "tree.right.activations: expected an integer"},
      {{"right", "activations"}, -1, "tree.right.activations: expected an integer in [0, "},
      {{"right", "left", "range"}, 0.5, "tree.right.left.range: expected an array of numbers"},
  };
  for (const auto& c : cases) {
    Value spec = valid_tree();
    at(spec, c.field) = c.value;
    EXPECT_TRUE(tree_rejects(spec, c.expected));
  }
}

TEST(TreeSpec, RejectsSizesOutOfRange) {
  Value spec = constant_leaf(2, {1});
  EXPECT_TRUE(tree_rejects(with(spec, "inputs", 0), "tree.inputs: expected an integer in [1, "));
  EXPECT_TRUE(tree_rejects(with(spec, "outputs", 0), "tree.outputs: expected an integer in [1, "));
  EXPECT_TRUE(tree_rejects(with(spec, "inputs", -3), "tree.inputs: expected an integer in [1, "));
  EXPECT_TRUE(tree_rejects(with(spec, "inputs", std::int64_t{1} << 40), "tree.inputs: expected an integer in [1, "));
}

// Counts that wrap in 32 bits (65536 x 65536 = 2^32, so "weights": [] once
// validated) or overflow into a bad_alloc are caught from the declared shape,
// before the weights array is read or anything allocated.
TEST(TreeSpec, RejectsShapesBeyondTheLimitsBeforeAllocating) {
  EXPECT_TRUE(tree_rejects(node_spec("linear", 65535, 65536, {}),
                           "tree.weights: expected at most 16777216 weights in a node, got 4294967296 "
                           "(a linear node with 65535 inputs and 65536 outputs)"));
  EXPECT_TRUE(tree_rejects(node_spec("perceptron", 2048, 1 << 20, {}),
                           "tree.outputs: expected an integer in [1, 65536], got 1048576"));
  EXPECT_TRUE(tree_rejects(node_spec("linear", 70000, 1, {}), "tree.inputs: expected an integer in [1, 65536], got 70000"));
  Value spec = valid_tree();
  at(spec, {"left", "inputs"}) = 70000;
  EXPECT_TRUE(tree_rejects(spec, "tree.left.inputs: expected an integer in [1, 65536], got 70000"));
  // A constant's count is its outputs, so the widest constant fits.
  EXPECT_EQ(Tree::from_spec(node_spec("constant", 65536, 65536, std::vector<double>(65536, 0.5))).num_weights(),
            65536);
}

TEST(TreeSpec, RejectsTheNodeOneWeightOverTheLimit) {
  // 4095 inputs x 4096 outputs is 2^24 weights exactly; one more input is over.
  EXPECT_TRUE(tree_rejects(node_spec("linear", 4096, 4096, {}),
                           "tree.weights: expected at most 16777216 weights in a node, got 16781312"));
}

TEST(TreeSpec, RejectsBadRanges) {
  Value spec = valid_tree();
  at(spec, {"left", "range"}) = Value::Array{1.0, 0.0};
  EXPECT_TRUE(tree_rejects(spec, "tree.left.range: expected [low, high] with low <= high"));
  at(spec, {"left", "range"}) = Value::Array{0.0, 0.5, 1.0};
  EXPECT_TRUE(tree_rejects(spec, "tree.left.range: expected 2 numbers, got 3"));
  at(spec, {"left", "range"}) = Value::Array{0.0, kInf};
  EXPECT_TRUE(tree_rejects(spec, "tree.left.range[1]: expected a finite number"));
}

TEST(TreeSpec, RejectsUnknownFields) {
  EXPECT_TRUE(tree_rejects(with(valid_tree(), "foo", 1), "tree.foo: unknown field"));
  Value spec = valid_tree();
  at(spec, {"right", "left", "weight"}) = Value::Array{1};
  EXPECT_TRUE(tree_rejects(spec, "tree.right.left.weight: unknown field"));
}

// A chain of `depth` splits, each with a leaf on the right.
Value chain_of_depth(int depth) {
  Value spec = constant_leaf(1, {0});
  for (int i = 0; i < depth; ++i) spec = split_spec({1, 0}, std::move(spec), constant_leaf(1, {1}));
  return spec;
}

TEST(TreeSpec, AcceptsTheDeepestAllowedTree) {
  const Tree tree = Tree::from_spec(chain_of_depth(256));
  EXPECT_EQ(tree.depth(), 256);
  EXPECT_EQ(tree.num_nodes(), 2 * 256 + 1);
}

TEST(TreeSpec, RejectsADepthBomb) {
  EXPECT_TRUE(tree_rejects(chain_of_depth(257), "the tree is deeper than 256 levels"));
  EXPECT_TRUE(tree_rejects(chain_of_depth(2000), "the tree is deeper than 256 levels"));
}

TEST(TreeSpec, DepthBombErrorNamesWhereItStopped) {
  std::string path = "tree";
  for (int i = 0; i < 257; ++i) path += ".left";
  EXPECT_TRUE(tree_rejects(chain_of_depth(300), path + ": the tree is deeper than 256 levels"));
}

// --- ActionSpace::from_spec ------------------------------------------------

TEST(ActionSpaceSpec, RoundTrips) {
  for (const ActionSpace& space : {ActionSpace::discrete(4), ActionSpace::discrete(2, -1),
                                   ActionSpace::box({-1.0, 0.0}, {1.0, 0.0})}) {
    EXPECT_EQ(ActionSpace::from_spec(space.to_spec()), space);
    EXPECT_EQ(ActionSpace::from_spec(space.to_spec()).to_spec(), space.to_spec());
  }
}

TEST(ActionSpaceSpec, ReadsDiscreteAndBox) {
  const ActionSpace d = ActionSpace::from_spec(with(discrete_space(), "start", 5));
  EXPECT_TRUE(d.is_discrete());
  EXPECT_EQ(d.n(), 3);
  EXPECT_EQ(d.start(), 5);
  const ActionSpace b = ActionSpace::from_spec(box_space());
  EXPECT_EQ(b.type(), ActionSpace::Type::box);
  EXPECT_EQ(b.low(), (std::vector<double>{-1.0, 0.0}));
  EXPECT_EQ(b.high(), (std::vector<double>{1.0, 10.0}));
}

TEST(ActionSpaceSpec, RejectsBadTypes) {
  EXPECT_TRUE(space_rejects(Value(2), "action_space: expected an object"));
  Value spec = discrete_space();
  erase(spec, "type");
  EXPECT_TRUE(space_rejects(spec, "action_space.type: required field is missing"));
  EXPECT_TRUE(space_rejects(with(discrete_space(), "type", "multi_discrete"), "action_space.type: expected one of"));
  EXPECT_TRUE(space_rejects(with(discrete_space(), "type", 1), "action_space.type: expected a string"));
}

TEST(ActionSpaceSpec, RejectsBadDiscreteFields) {
  Value missing = discrete_space();
  erase(missing, "n");
  EXPECT_TRUE(space_rejects(missing, "action_space.n: required field is missing"));
  EXPECT_TRUE(space_rejects(with(discrete_space(), "n", 0), "action_space.n: expected an integer in [1, "));
  EXPECT_TRUE(space_rejects(with(discrete_space(), "n", "3"), "action_space.n: expected an integer"));
  EXPECT_TRUE(space_rejects(with(discrete_space(), "n", 2.5), "action_space.n: expected an integer"));
  EXPECT_TRUE(space_rejects(with(discrete_space(), "start", "0"), "action_space.start: expected an integer"));
  EXPECT_TRUE(space_rejects(with(discrete_space(), "low", Value::Array{0.0}), "action_space.low: unknown field"));
}

TEST(ActionSpaceSpec, RejectsBadBoxFields) {
  Value missing = box_space();
  erase(missing, "low");
  EXPECT_TRUE(space_rejects(missing, "action_space.low: required field is missing"));
  EXPECT_TRUE(space_rejects(with(box_space(), "high", Value::Array{1.0}), "action_space.high: expected 2 numbers, got 1"));
  EXPECT_TRUE(space_rejects(with(with(box_space(), "low", Value::Array{}), "high", Value::Array{}),
                            "action_space.low: expected at least one bound"));
  EXPECT_TRUE(space_rejects(with(box_space(), "low", Value::Array{-1.0, 11.0}), "action_space.low[1]: low 11"));
  EXPECT_TRUE(space_rejects(with(box_space(), "high", Value::Array{kInf, 1.0}),
                            "action_space.high[0]: expected a finite number"));
  EXPECT_TRUE(space_rejects(with(box_space(), "low", Value::Array{"a", 0.0}), "action_space.low[0]: expected a number"));
  EXPECT_TRUE(space_rejects(with(box_space(), "n", 2), "action_space.n: unknown field"));
}

TEST(ActionSpaceSpec, UsesTheGivenPath) {
  EXPECT_TRUE(throws_spec_error([] { (void)ActionSpace::from_spec(Value(Value::Object{}), "cfg.space"); },
                                "cfg.space.type: required field is missing"));
}

// --- Policy::from_spec -----------------------------------------------------

TEST(PolicySpec, ReadsAValidPolicy) {
  const Policy policy = Policy::from_spec(valid_policy());
  EXPECT_EQ(policy.tree().inputs(), 2);
  EXPECT_EQ(policy.action_space(), ActionSpace::discrete(2));
  EXPECT_EQ(policy.env_id(), "CartPole-v1");
}

TEST(PolicySpec, EnvIdIsOptional) {
  EXPECT_FALSE(Policy::from_spec(with(valid_policy(), "env_id", Value())).env_id().has_value());
  Value spec = valid_policy();
  erase(spec, "env_id");
  EXPECT_FALSE(Policy::from_spec(spec).env_id().has_value());
}

TEST(PolicySpec, RejectsANonObject) { EXPECT_TRUE(policy_rejects(Value("policy"), "expected an object")); }

TEST(PolicySpec, RejectsTheWrongFormatOrVersion) {
  Value missing = valid_policy();
  erase(missing, "format");
  EXPECT_TRUE(policy_rejects(missing, "format: required field is missing"));
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "format", "treevo"), "format: expected \"treevo-policy\""));
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "format", 1), "format: expected a string"));
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "version", 3), "version: this treevo reads versions 1 to 2, got 3"));
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "version", "1"), "version: expected an integer"));
}

TEST(PolicySpec, RejectsABadObservationDim) {
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "observation_dim", 0), "observation_dim: expected an integer in [1, "));
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "observation_dim", "2"), "observation_dim: expected an integer"));
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "observation_dim", 3),
                             "tree.inputs: the tree takes 2 inputs, observation_dim says 3"));
}

TEST(PolicySpec, RejectsBadParts) {
  Value spec = valid_policy();
  at(spec, {"action_space", "n"}) = 0;
  EXPECT_TRUE(policy_rejects(spec, "action_space.n: expected an integer in [1, "));
  spec = valid_policy();
  at(spec, {"tree", "left", "weights"}) = Value::Array{1};
  EXPECT_TRUE(policy_rejects(spec, "tree.left.weights: expected 6 numbers, got 1"));
  spec = valid_policy();
  at(spec, {"tree", "right", "function"}) = "perceptron";
  EXPECT_TRUE(policy_rejects(spec, "tree.right.function"));
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "env_id", 5), "env_id: expected a string or null"));
}

TEST(PolicySpec, RejectsMissingParts) {
  for (const char* key : {"version", "observation_dim", "action_space", "tree"}) {
    Value spec = valid_policy();
    erase(spec, key);
    EXPECT_TRUE(policy_rejects(spec, std::string(key) + ": required field is missing"));
  }
}

TEST(PolicySpec, RejectsATreeThatDoesNotFitTheActionSpace) {
  Value spec = valid_policy();
  at(spec, {"action_space", "n"}) = 3;
  EXPECT_TRUE(policy_rejects(spec, "tree: the leaves have 2 outputs, action_space needs 3"));
  at(spec, {"action_space"}) = box_space();
  EXPECT_NO_THROW((void)Policy::from_spec(spec));
  at(spec, {"action_space"}) = with(box_space(), "low", Value::Array{0.0, 0.0, 0.0});
  at(spec, {"action_space", "high"}) = Value::Array{1.0, 1.0, 1.0};
  EXPECT_TRUE(policy_rejects(spec, "tree: the leaves have 2 outputs, action_space needs 3"));
}

TEST(PolicySpec, RejectsUnknownFields) {
  EXPECT_TRUE(policy_rejects(with(valid_policy(), "comment", "hi"), "comment: unknown field"));
  Value spec = valid_policy();
  at(spec, {"action_space", "shape"}) = Value::Array{2};
  EXPECT_TRUE(policy_rejects(spec, "action_space.shape: unknown field"));
  spec = valid_policy();
  at(spec, {"tree", "right", "right", "bias"}) = 0.0;
  EXPECT_TRUE(policy_rejects(spec, "tree.right.right.bias: unknown field"));
}

TEST(PolicySpec, RejectsADepthBombInTheTree) {
  EXPECT_TRUE(policy_rejects(with(with(valid_policy(), "tree", chain_of_depth(400)), "observation_dim", 1),
                             "the tree is deeper than 256 levels"));
}

// --- join_path -------------------------------------------------------------

TEST(SpecPath, JoinsKeysAndIndices) {
  EXPECT_EQ(join_path("", "format"), "format");
  EXPECT_EQ(join_path("tree", "left"), "tree.left");
  EXPECT_EQ(join_path("tree.weights", std::size_t{3}), "tree.weights[3]");
  EXPECT_STREQ(SpecError("tree.left", "bad").what(), "tree.left: bad");
  EXPECT_STREQ(SpecError("", "bad").what(), "bad");
}

}  // namespace
}  // namespace treevo
