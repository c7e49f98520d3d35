#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "eigen_assertions.hpp"
#include "treevo/function.hpp"
#include "treevo/rng.hpp"

namespace treevo {
namespace {

using testing::to_eigen;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }

Function make(FunctionKind kind, int inputs, int outputs, const std::vector<double>& weights) {
  Function f(kind, inputs, outputs);
  f.set_weights(weights);
  return f;
}

// W = [[1, 2, 3], [4, 5, -6]] row-major, then b = [0.5, -1].
const std::vector<double> kLinearWeights{1, 2, 3, 4, 5, -6, 0.5, -1};
const Eigen::Vector3d kX(1.0, -1.0, 2.0);
// W x + b, by hand.
const Eigen::Vector2d kAffine(1.0 - 2 + 6 + 0.5, 4.0 - 5 - 12 - 1);

Eigen::VectorXd evaluate(Function& f, const Eigen::VectorXd& x) {
  Eigen::VectorXd out(f.outputs());
  f.evaluate(x, out);
  return out;
}

TEST(Function, WeightsStartAtZero) {
  for (FunctionKind kind : {FunctionKind::constant, FunctionKind::linear, FunctionKind::perceptron}) {
    Function f(kind, 3, 2);
    EXPECT_EIGEN_EQ(to_eigen(f.weights()), Eigen::VectorXd::Zero(f.num_weights()));
  }
}

TEST(Function, WeightCounts) {
  EXPECT_EQ(Function(FunctionKind::constant, 5, 3).num_weights(), 3);
  EXPECT_EQ(Function(FunctionKind::linear, 5, 3).num_weights(), 3 * 6);
  EXPECT_EQ(Function(FunctionKind::perceptron, 5, 3).num_weights(), 3 * 6);
  EXPECT_EQ(Function(FunctionKind::linear, 1, 1).num_weights(), 2);
  EXPECT_EQ(Function(FunctionKind::constant, 24, 1).num_weights(), 1);
}

TEST(Function, ShapesBeyondTheLimitsThrowBeforeAllocating) {
  EXPECT_EQ(weight_count(FunctionKind::linear, 65535, 65536), std::int64_t{1} << 32);  // no 32-bit wrap
  const auto message = [](FunctionKind kind, int inputs, int outputs) {
    try {
      Function f(kind, inputs, outputs);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(FunctionKind::linear, 65535, 65536),
            "weights: expected at most 16777216 weights in a node, got 4294967296 (a linear node with 65535 inputs "
            "and 65536 outputs)");
  EXPECT_EQ(message(FunctionKind::perceptron, 2048, 1 << 20), "outputs: expected at most 65536, got 1048576");
  EXPECT_EQ(message(FunctionKind::linear, 70000, 1), "inputs: expected at most 65536, got 70000");
  EXPECT_EQ(message(FunctionKind::linear, 0, 1), "inputs: expected at least 1, got 0");
  EXPECT_EQ(message(FunctionKind::constant, 1, -2), "outputs: expected at least 1, got -2");
  EXPECT_EQ(Function(FunctionKind::constant, 65536, 65536).num_weights(), 65536);
  EXPECT_EQ(Function(FunctionKind::linear, 4095, 4096).num_weights(), 1 << 24);  // exactly the limit
}

TEST(Function, AccessorsReportConstructorArguments) {
  Function f(FunctionKind::perceptron, 4, 3);
  EXPECT_EQ(f.kind(), FunctionKind::perceptron);
  EXPECT_EQ(f.inputs(), 4);
  EXPECT_EQ(f.outputs(), 3);
  EXPECT_TRUE(f.learnable());
  EXPECT_FALSE(f.range().has_value());
  EXPECT_EQ(f.activations(), 0u);
}

TEST(Function, RejectsEmptyShapes) {
  EXPECT_THROW(Function(FunctionKind::linear, 0, 1), std::invalid_argument);
  EXPECT_THROW(Function(FunctionKind::linear, 1, 0), std::invalid_argument);
  EXPECT_THROW(Function(FunctionKind::constant, -1, 2), std::invalid_argument);
}

TEST(Function, ConstantOutputsItsWeights) {
  Function f = make(FunctionKind::constant, 3, 2, {1.5, -2.25});
  EXPECT_EIGEN_EQ(evaluate(f, kX), Eigen::Vector2d(1.5, -2.25));
  EXPECT_EIGEN_EQ(evaluate(f, Eigen::Vector3d(-7, 8, 9)), Eigen::Vector2d(1.5, -2.25));
  EXPECT_EQ(f.first_output(kX), 1.5);
}

TEST(Function, LinearIsRowMajorWeightsThenBias) {
  Function f = make(FunctionKind::linear, 3, 2, kLinearWeights);
  EXPECT_EIGEN_EQ(evaluate(f, kX), kAffine);
  EXPECT_EQ(f.first_output(kX), kAffine[0]);
}

TEST(Function, LinearWithOneInput) {
  Function f = make(FunctionKind::linear, 1, 3, {2, -1, 0.5, 10, 20, 30});
  EXPECT_EIGEN_EQ(evaluate(f, Eigen::VectorXd::Constant(1, 4.0)), Eigen::Vector3d(18, 16, 32));
}

TEST(Function, PerceptronIsLogisticOfAffine) {
  Function f = make(FunctionKind::perceptron, 3, 2, kLinearWeights);
  const Eigen::Vector2d expected(logistic(kAffine[0]), logistic(kAffine[1]));
  EXPECT_EIGEN_NEAR(evaluate(f, kX), expected, 1e-15);
  EXPECT_NEAR(f.first_output(kX), expected[0], 1e-15);
}

TEST(Function, PerceptronOfZeroIsExactlyOneHalf) {
  Function f(FunctionKind::perceptron, 2, 3);
  EXPECT_EIGEN_EQ(evaluate(f, Eigen::Vector2d(5, -3)), Eigen::Vector3d::Constant(0.5));
  EXPECT_EQ(f.first_output(Eigen::Vector2d(5, -3)), 0.5);
}

TEST(Function, PerceptronSaturatesInsteadOfOverflowing) {
  Function f = make(FunctionKind::perceptron, 1, 2, {1000, -1000, 0, 0});
  EXPECT_EIGEN_NEAR(evaluate(f, Eigen::VectorXd::Ones(1)), Eigen::Vector2d(1.0, 0.0), 1e-300);
}

TEST(Function, FirstOutputAgreesWithEvaluate) {
  Rng rng(7);
  for (FunctionKind kind : {FunctionKind::constant, FunctionKind::linear, FunctionKind::perceptron}) {
    Function f(kind, 6, 3);
    f.randomize(rng, -2, 2);
    Eigen::VectorXd x(6);
    for (double& v : x) v = rng.uniform(-3, 3);
    EXPECT_NEAR(f.first_output(x), evaluate(f, x)[0], 1e-12) << to_string(kind);
  }
}

TEST(Function, LearnableByDefaultAndFixedOnRequest) {
  Function f(FunctionKind::linear, 3, 2);
  EXPECT_EQ(f.num_learnable(), 8);
  f.set_learnable(false);
  EXPECT_FALSE(f.learnable());
  EXPECT_EQ(f.num_learnable(), 0);
  EXPECT_EQ(f.num_weights(), 8);
  f.set_learnable(true);
  EXPECT_EQ(f.num_learnable(), 8);
}

TEST(Function, TakeWeightsConsumesItsShareAndHandsBackTheRest) {
  Function f(FunctionKind::linear, 2, 1);
  const std::vector<double> flat{1, 2, 3, 4, 5};
  const std::span<const double> rest = f.take_weights(flat);
  EXPECT_EIGEN_EQ(to_eigen(f.weights()), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(rest.data(), flat.data() + 3);
  EXPECT_EQ(rest.size(), 2u);
}

TEST(Function, TakeWeightsWhenFixedConsumesNothing) {
  Function f = make(FunctionKind::linear, 2, 1, {7, 8, 9});
  f.set_learnable(false);
  const std::vector<double> flat{1, 2, 3, 4, 5};
  const std::span<const double> rest = f.take_weights(flat);
  EXPECT_EIGEN_EQ(to_eigen(f.weights()), Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(rest.data(), flat.data());
  EXPECT_EQ(rest.size(), flat.size());
}

TEST(Function, PutWeightsWritesItsShareAndHandsBackTheRest) {
  const Function f = make(FunctionKind::constant, 4, 2, {-1, 1});
  std::vector<double> flat{9, 9, 9, 9};
  const std::span<double> rest = f.put_weights(flat);
  EXPECT_EQ(flat, (std::vector<double>{-1, 1, 9, 9}));
  EXPECT_EQ(rest.data(), flat.data() + 2);
  EXPECT_EQ(rest.size(), 2u);
}

TEST(Function, PutWeightsWhenFixedWritesNothing) {
  Function f = make(FunctionKind::constant, 4, 2, {-1, 1});
  f.set_learnable(false);
  std::vector<double> flat{9, 9, 9, 9};
  const std::span<double> rest = f.put_weights(flat);
  EXPECT_EQ(flat, (std::vector<double>{9, 9, 9, 9}));
  EXPECT_EQ(rest.data(), flat.data());
  EXPECT_EQ(rest.size(), flat.size());
}

TEST(Function, RangeClampsEveryOutput) {
  Function f = make(FunctionKind::linear, 3, 2, kLinearWeights);  // W x + b = [5.5, -14]
  f.set_range(OutputRange{-1.0, 2.0});
  EXPECT_EIGEN_EQ(evaluate(f, kX), Eigen::Vector2d(2.0, -1.0));
  EXPECT_EQ(f.first_output(kX), 2.0);
  EXPECT_EIGEN_EQ(evaluate(f, -kX), Eigen::Vector2d(-1.0, 2.0));  // [-4.5, 12]
}

TEST(Function, RangeLeavesOutputsInsideItAlone) {
  Function f = make(FunctionKind::linear, 3, 2, kLinearWeights);
  f.set_range(OutputRange{-20.0, 20.0});
  EXPECT_EIGEN_EQ(evaluate(f, kX), kAffine);
}

TEST(Function, RangeClampsConstantsAndPerceptrons) {
  Function c = make(FunctionKind::constant, 1, 3, {-5, 0.25, 5});
  c.set_range(OutputRange{0.0, 1.0});
  EXPECT_EIGEN_EQ(evaluate(c, Eigen::VectorXd::Zero(1)), Eigen::Vector3d(0.0, 0.25, 1.0));
  EXPECT_EQ(c.first_output(Eigen::VectorXd::Zero(1)), 0.0);

  Function p(FunctionKind::perceptron, 1, 1);  // always 0.5
  p.set_range(OutputRange{0.75, 0.75});
  EXPECT_EIGEN_EQ(evaluate(p, Eigen::VectorXd::Zero(1)), Eigen::VectorXd::Constant(1, 0.75));
}

TEST(Function, RangeCanBeCleared) {
  Function f = make(FunctionKind::linear, 3, 2, kLinearWeights);
  f.set_range(OutputRange{0.0, 1.0});
  f.set_range(std::nullopt);
  EXPECT_FALSE(f.range().has_value());
  EXPECT_EIGEN_EQ(evaluate(f, kX), kAffine);
}

TEST(Function, SetRangeRejectsInvertedAndNonFiniteBounds) {
  Function f(FunctionKind::linear, 2, 1);
  f.set_range(OutputRange{-1.0, 1.0});
  for (OutputRange bad : {OutputRange{1.0, 0.0}, OutputRange{kNaN, 1.0}, OutputRange{0.0, kNaN},
                          OutputRange{-kInf, 0.0}, OutputRange{0.0, kInf}}) {
    EXPECT_THROW(f.set_range(bad), std::invalid_argument) << bad.low << ", " << bad.high;
    EXPECT_EQ(f.range(), (OutputRange{-1.0, 1.0}));
  }
  EXPECT_NO_THROW(f.set_range(OutputRange{0.5, 0.5}));
}

TEST(Function, EvaluateAndEvaluateFirstCountActivationsFirstOutputDoesNot) {
  Function f = make(FunctionKind::linear, 3, 2, kLinearWeights);
  Eigen::VectorXd out(2);
  f.evaluate(kX, out);
  EXPECT_EQ(f.activations(), 1u);
  f.evaluate(kX, out);
  EXPECT_EQ(f.activations(), 2u);
  EXPECT_EQ(f.evaluate_first(kX), kAffine[0]);
  EXPECT_EQ(f.activations(), 3u);
  (void)f.first_output(kX);
  EXPECT_EQ(f.activations(), 3u);
  f.set_activations(41);
  f.evaluate(kX, out);
  EXPECT_EQ(f.activations(), 42u);
}

TEST(Function, CopyKeepsEverything) {
  Function f = make(FunctionKind::perceptron, 3, 2, kLinearWeights);
  f.set_learnable(false);
  f.set_range(OutputRange{0.1, 0.9});
  f.set_activations(17);
  Function copy = f;
  EXPECT_EQ(copy.kind(), f.kind());
  EXPECT_EQ(copy.inputs(), f.inputs());
  EXPECT_EQ(copy.outputs(), f.outputs());
  EXPECT_EIGEN_EQ(to_eigen(copy.weights()), to_eigen(f.weights()));
  EXPECT_FALSE(copy.learnable());
  EXPECT_EQ(copy.range(), f.range());
  EXPECT_EQ(copy.activations(), 17u);
  EXPECT_EIGEN_EQ(evaluate(copy, kX), evaluate(f, kX));
}

TEST(Function, CopyOwnsItsWeights) {
  const Function f = make(FunctionKind::linear, 3, 2, kLinearWeights);
  Function copy = f;
  copy.set_weights(std::vector<double>(8, 0.0));
  EXPECT_EIGEN_EQ(to_eigen(f.weights()), to_eigen(kLinearWeights));
}

TEST(Function, SetWeightsRejectsWrongLength) {
  Function f = make(FunctionKind::linear, 3, 2, kLinearWeights);
  EXPECT_THROW(f.set_weights(std::vector<double>(7, 1.0)), std::invalid_argument);
  EXPECT_THROW(f.set_weights(std::vector<double>(9, 1.0)), std::invalid_argument);
  EXPECT_THROW(f.set_weights({}), std::invalid_argument);
  EXPECT_EIGEN_EQ(to_eigen(f.weights()), to_eigen(kLinearWeights));
}

TEST(Function, SetWeightsRejectsNonFiniteAndKeepsTheOldWeights) {
  Function f = make(FunctionKind::constant, 1, 3, {1, 2, 3});
  for (double bad : {kNaN, kInf, -kInf}) {
    EXPECT_THROW(f.set_weights(std::vector<double>{0, 0, bad}), std::invalid_argument);
    EXPECT_THROW(f.set_weights(std::vector<double>{bad, 0, 0}), std::invalid_argument);
    EXPECT_EIGEN_EQ(to_eigen(f.weights()), Eigen::Vector3d(1, 2, 3));
  }
}

TEST(Function, RandomizeDrawsInRangeAndDependsOnlyOnTheSeed) {
  Function a(FunctionKind::linear, 5, 4);
  Function b(FunctionKind::linear, 5, 4);
  Rng ra(3), rb(3);
  a.randomize(ra, -0.5, 0.25);
  b.randomize(rb, -0.5, 0.25);
  EXPECT_EIGEN_EQ(to_eigen(a.weights()), to_eigen(b.weights()));
  for (double w : a.weights()) {
    EXPECT_GE(w, -0.5);
    EXPECT_LT(w, 0.25);
  }
  Rng rc(4);
  b.randomize(rc, -0.5, 0.25);
  EXPECT_NE(to_eigen(a.weights()), to_eigen(b.weights()));
}

TEST(FunctionKind, ParsesEveryKindAndRoundTripsThroughToString) {
  for (FunctionKind kind : {FunctionKind::constant, FunctionKind::linear, FunctionKind::perceptron, FunctionKind::axis})
    EXPECT_EQ(parse_function_kind(to_string(kind)), kind);
  EXPECT_EQ(to_string(FunctionKind::perceptron), "perceptron");
}

TEST(FunctionKind, ParseRejectsUnknownNamesAndListsTheKinds) {
  for (const char* bad : {"", "Linear", "sigmoid", "constant ", "perceptrons"}) {
    try {
      parse_function_kind(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("constant"), std::string::npos) << message;
      EXPECT_NE(message.find("linear"), std::string::npos) << message;
      EXPECT_NE(message.find("perceptron"), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace treevo
