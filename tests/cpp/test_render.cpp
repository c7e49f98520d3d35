#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "spec_builders.hpp"
#include "treevo/render.hpp"

namespace treevo {
namespace {

using testing::constant_leaf;
using testing::node_spec;
using testing::split_spec;
using testing::with;

// if 0.31*x0 - 1.2*x3 + 0.1 >= 0: [1, -0.5] else: [2*x1 + 0.5, -3]
Tree three_node_tree() {
  return Tree::from_spec(split_spec({0.31, 0, 0, -1.2, 0.1}, constant_leaf(4, {1, -0.5}),
                                    node_spec("linear", 4, 2, {0, 2, 0, 0, 0, 0, 0, 0, 0.5, -3})));
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(Rules, ThreeNodeTree) {
  EXPECT_EQ(to_rules(three_node_tree()),
            "if 0.31*x0 - 1.2*x3 + 0.1 >= 0:\n"
            "    return [1, -0.5]\n"
            "else:\n"
            "    return [\n"
            "        2*x1 + 0.5,\n"
            "        -3,\n"
            "    ]\n");
}

TEST(Rules, SingleLeafIsOneReturn) {
  EXPECT_EQ(to_rules(Tree::from_spec(constant_leaf(3, {0.25}))), "return [0.25]\n");
}

TEST(Rules, UsesInputNamesAndFallsBackToXi) {
  RenderOptions options;
  options.input_names = {"cart", "", "angle"};  // x1 unnamed, x3 beyond the list
  EXPECT_EQ(to_rules(Tree::from_spec(split_spec({1, 2, -3, 4, 0}, constant_leaf(4, {0}), constant_leaf(4, {1}))),
                     options),
            "if cart + 2*x1 - 3*angle + 4*x3 >= 0:\n"
            "    return [0]\n"
            "else:\n"
            "    return [1]\n");
}

TEST(Rules, ADiscretePolicysConstantLeafPrintsTheActionItChooses) {
  // Ties go to the first largest output, as the policy decodes them; a leaf that computes its
  // outputs (the linear one) is printed as before.
  const Tree tree = Tree::from_spec(split_spec({1, 0, 0, 0, 0}, constant_leaf(4, {0.5, 2, 2}),
                                               node_spec("linear", 4, 3, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3})));
  RenderOptions options;
  options.actions = ActionSpace::discrete(3, 5);
  options.action_names = {"left", ""};  // action 6 unnamed, action 7 beyond the list
  EXPECT_EQ(lines(to_rules(tree, options))[1], "    return action 6");
  const auto with_actions = lines(to_rules(tree, options)), without = lines(to_rules(tree));
  EXPECT_EQ(std::vector<std::string>(with_actions.begin() + 2, with_actions.end()),
            std::vector<std::string>(without.begin() + 2, without.end()));
  options.action_names = {"left", "right", "up"};
  EXPECT_EQ(lines(to_rules(tree, options))[1], "    return right");
  EXPECT_NE(to_dot(tree, options).find("label=\"right\""), std::string::npos);
  options.actions = ActionSpace::box({0, 0, 0}, {1, 1, 1});  // a constant leaf is then a point, printed as one
  EXPECT_EQ(lines(to_rules(tree, options))[1], "    return [0.5, 2, 2]");
}

TEST(Rules, PerceptronLeavesAndRanges) {
  const Tree tree = Tree::from_spec(
      with(node_spec("perceptron", 3, 2, {0, 0, -1, 0.5, 0, 0, 0, 0.25}), "range", Value::Array{0.0, 0.75}));
  EXPECT_EQ(to_rules(tree),
            "return clip([\n"
            "    logistic(-x2),\n"
            "    logistic(0.5*x0 + 0.25),\n"
            "], 0, 0.75)\n");
}

TEST(Rules, PrecisionOption) {
  const Tree tree = Tree::from_spec(constant_leaf(1, {0.123456789, -2.0 / 3.0}));
  EXPECT_EQ(to_rules(tree), "return [0.123, -0.667]\n");
  RenderOptions options;
  options.precision = 6;
  EXPECT_EQ(to_rules(tree, options), "return [0.123457, -0.666667]\n");
}

TEST(Rules, NestedSplitsIndentFourSpacesPerLevel) {
  const Tree tree = Tree::from_spec(split_spec(
      {1, 0}, split_spec({0, -1}, constant_leaf(1, {1}), constant_leaf(1, {2})), constant_leaf(1, {3})));
  EXPECT_EQ(to_rules(tree),
            "if x0 >= 0:\n"
            "    if -1 >= 0:\n"
            "        return [1]\n"
            "    else:\n"
            "        return [2]\n"
            "else:\n"
            "    return [3]\n");
}

TEST(Dot, ThreeNodeTreeLabelsEachNodeWithItsShareOfTheSteps) {
  Tree tree = three_node_tree();
  for (int step = 0; step < 3; ++step) tree.activate(Eigen::Vector4d(1, 0, 0, 0));
  tree.activate(Eigen::Vector4d(0, 0, 0, 1));
  EXPECT_EQ(to_dot(tree),
            "digraph tree {\n"
            "  n0 [shape=ellipse, label=\"0.31*x0 - 1.2*x3 + 0.1 >= 0\\n100 % of steps (4)\"];\n"
            "  n1 [shape=box, label=\"[1, -0.5]\\n75 % of steps (3)\"];\n"
            "  n2 [shape=box, label=\"[\\l    2*x1 + 0.5,\\l    -3,\\l]\\l25 % of steps (1)\"];\n"
            "  n0 -> n1 [label=\"yes\"];\n"
            "  n0 -> n2 [label=\"no\"];\n"
            "}\n");
}

TEST(Dot, AnUnprofiledTreeHasNoShares) {
  const std::string text = to_dot(three_node_tree());
  EXPECT_EQ(text.find("% of steps"), std::string::npos) << text;
  EXPECT_NE(text.find("label=\"[1, -0.5]\"]"), std::string::npos) << text;
  EXPECT_NE(text.find("label=\"[\\l    2*x1 + 0.5,\\l    -3,\\l]\\l\"]"), std::string::npos) << text;
}

TEST(Dot, OneLinePerNodeAndLabelledEdges) {
  const Tree tree = Tree::from_spec(split_spec(
      {1, 0}, split_spec({0, -1}, constant_leaf(1, {1}), constant_leaf(1, {2})), constant_leaf(1, {3})));
  const std::vector<std::string> text = lines(to_dot(tree));
  ASSERT_GE(text.size(), 2u);
  EXPECT_EQ(text.front(), "digraph tree {");
  EXPECT_EQ(text.back(), "}");
  const auto count = [&](const std::string& needle) {
    return std::count_if(text.begin(), text.end(),
                         [&](const std::string& l) { return l.find(needle) != std::string::npos; });
  };
  EXPECT_EQ(count("[shape="), tree.num_nodes());
  EXPECT_EQ(count("[shape=ellipse"), 2);
  EXPECT_EQ(count("[shape=box"), 3);
  EXPECT_EQ(count(" -> "), tree.num_nodes() - 1);
  // Pre-order ids: 0 -> {1 -> {2, 3}, 4}.
  for (const char* edge : {"  n0 -> n1 [label=\"yes\"];", "  n0 -> n4 [label=\"no\"];",
                           "  n1 -> n2 [label=\"yes\"];", "  n1 -> n3 [label=\"no\"];"})
    EXPECT_EQ(count(edge), 1) << edge;
}

TEST(Dot, EscapesQuotesInNames) {
  RenderOptions options;
  options.input_names = {"say \"hi\""};
  const std::string dot =
      to_dot(Tree::from_spec(split_spec({1, 0}, constant_leaf(1, {0}), constant_leaf(1, {1}))), options);
  EXPECT_NE(dot.find("label=\"say \\\"hi\\\" >= 0"), std::string::npos) << dot;
}

}  // namespace
}  // namespace treevo
