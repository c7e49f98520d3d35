#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "treevo/action_space.hpp"

namespace treevo {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::VectorXd vec(std::initializer_list<double> xs) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(xs.size()));
  Eigen::Index i = 0;
  for (double x : xs) v[i++] = x;
  return v;
}

std::vector<double> decode_box(const ActionSpace& space, const Eigen::VectorXd& output) {
  std::vector<double> action(space.low().size(), kNaN);
  space.decode_box(output, action.data());
  return action;
}

TEST(ActionSpace, DiscreteAccessors) {
  const ActionSpace space = ActionSpace::discrete(4, -2);
  EXPECT_TRUE(space.is_discrete());
  EXPECT_EQ(space.type(), ActionSpace::Type::discrete);
  EXPECT_EQ(space.n(), 4);
  EXPECT_EQ(space.start(), -2);
  EXPECT_EQ(space.tree_outputs(), 4);
  EXPECT_EQ(ActionSpace::discrete(3).start(), 0);
}

TEST(ActionSpace, DiscreteNeedsAtLeastOneAction) {
  EXPECT_THROW(ActionSpace::discrete(0), std::invalid_argument);
  EXPECT_THROW(ActionSpace::discrete(-1), std::invalid_argument);
  EXPECT_NO_THROW(ActionSpace::discrete(1));
}

TEST(ActionSpace, DiscreteIsTheArgmax) {
  const ActionSpace space = ActionSpace::discrete(4);
  EXPECT_EQ(space.decode_discrete(vec({0.1, 0.7, 0.3, 0.2})), 1);
  EXPECT_EQ(space.decode_discrete(vec({0.9, 0.7, 0.3, 0.2})), 0);
  EXPECT_EQ(space.decode_discrete(vec({0.1, 0.7, 0.3, 0.8})), 3);
  EXPECT_EQ(space.decode_discrete(vec({-5, -3, -4, -6})), 1);
}

TEST(ActionSpace, DiscreteTiesGoToTheFirst) {
  const ActionSpace space = ActionSpace::discrete(4);
  EXPECT_EQ(space.decode_discrete(vec({0.2, 0.9, 0.9, 0.9})), 1);
  EXPECT_EQ(space.decode_discrete(vec({0.5, 0.5, 0.5, 0.5})), 0);
  EXPECT_EQ(space.decode_discrete(vec({0.0, -0.0, 0.0, -0.0})), 0);
}

TEST(ActionSpace, DiscreteAddsTheStart) {
  EXPECT_EQ(ActionSpace::discrete(3, 10).decode_discrete(vec({0, 0, 1})), 12);
  EXPECT_EQ(ActionSpace::discrete(3, -1).decode_discrete(vec({1, 0, 0})), -1);
  EXPECT_EQ(ActionSpace::discrete(1, 7).decode_discrete(vec({-100})), 7);
}

TEST(ActionSpace, BoxAccessors) {
  const ActionSpace space = ActionSpace::box({-1, 0, 5}, {1, 10, 5});
  EXPECT_FALSE(space.is_discrete());
  EXPECT_EQ(space.type(), ActionSpace::Type::box);
  EXPECT_EQ(space.tree_outputs(), 3);
  EXPECT_EQ(space.low(), (std::vector<double>{-1, 0, 5}));
  EXPECT_EQ(space.high(), (std::vector<double>{1, 10, 5}));
}

TEST(ActionSpace, BoxRescalesTheUnitInterval) {
  const ActionSpace space = ActionSpace::box({-2, 0, 5}, {2, 10, 5});
  EXPECT_EQ(decode_box(space, vec({0.5, 0.25, 0.3})), (std::vector<double>{0, 2.5, 5}));
  EXPECT_EQ(decode_box(space, vec({0, 0, 0})), (std::vector<double>{-2, 0, 5}));
  EXPECT_EQ(decode_box(space, vec({1, 1, 1})), (std::vector<double>{2, 10, 5}));
}

TEST(ActionSpace, BoxClipsOutputsIntoTheUnitIntervalFirst) {
  const ActionSpace space = ActionSpace::box({-2, 0}, {2, 10});
  EXPECT_EQ(decode_box(space, vec({1.5, -0.5})), (std::vector<double>{2, 0}));
  EXPECT_EQ(decode_box(space, vec({-1e300, 1e300})), (std::vector<double>{-2, 10}));
  EXPECT_EQ(decode_box(space, vec({-kInf, kInf})), (std::vector<double>{-2, 10}));
}

TEST(ActionSpace, BoxWritesOnlyItsDimension) {
  const ActionSpace space = ActionSpace::box({0}, {1});
  std::vector<double> action{kNaN, 42.0};
  space.decode_box(vec({0.75}), action.data());
  EXPECT_EQ(action[0], 0.75);
  EXPECT_EQ(action[1], 42.0);
}

TEST(ActionSpace, BoxValidatesItsBounds) {
  EXPECT_THROW(ActionSpace::box({}, {}), std::invalid_argument);
  EXPECT_THROW(ActionSpace::box({0, 0}, {1}), std::invalid_argument);
  EXPECT_THROW(ActionSpace::box({0}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(ActionSpace::box({0, 2}, {1, 1}), std::invalid_argument);
  EXPECT_THROW(ActionSpace::box({-kInf}, {1}), std::invalid_argument);
  EXPECT_THROW(ActionSpace::box({0}, {kInf}), std::invalid_argument);
  EXPECT_THROW(ActionSpace::box({kNaN}, {1}), std::invalid_argument);
  EXPECT_THROW(ActionSpace::box({0}, {kNaN}), std::invalid_argument);
  EXPECT_NO_THROW(ActionSpace::box({3}, {3}));
}

TEST(ActionSpace, ToSpec) {
  EXPECT_EQ(ActionSpace::discrete(3).to_spec(), Value(Value::Object{{"type", "discrete"}, {"n", 3}}));
  EXPECT_EQ(ActionSpace::discrete(3, 1).to_spec(), Value(Value::Object{{"type", "discrete"}, {"n", 3}, {"start", 1}}));
  EXPECT_EQ(ActionSpace::box({-1}, {2}).to_spec(),
            Value(Value::Object{{"type", "box"}, {"low", Value::Array{-1.0}}, {"high", Value::Array{2.0}}}));
}

TEST(ActionSpace, Equality) {
  EXPECT_EQ(ActionSpace::discrete(3), ActionSpace::discrete(3, 0));
  EXPECT_NE(ActionSpace::discrete(3), ActionSpace::discrete(3, 1));
  EXPECT_NE(ActionSpace::discrete(3), ActionSpace::discrete(4));
  EXPECT_EQ(ActionSpace::box({0}, {1}), ActionSpace::box({0}, {1}));
  EXPECT_NE(ActionSpace::box({0}, {1}), ActionSpace::box({0}, {2}));
}

}  // namespace
}  // namespace treevo
