#pragma once
// The functions a node can hold: constant (outputs its weights), linear
// (W x + b), perceptron (logistic(W x + b)) and, as a split only, axis
// (x[feature] - threshold: one feature tested against one learned threshold).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "treevo/rng.hpp"
#include "treevo/value.hpp"

namespace treevo {

enum class FunctionKind { constant, linear, perceptron, axis };

std::string_view to_string(FunctionKind kind);
// Throws std::invalid_argument naming the accepted kinds.
FunctionKind parse_function_kind(std::string_view name);

// The weights a function of this shape holds, in 64 bits so that no shape
// wraps (65535 inputs x 65536 outputs is 2^32 weights).
std::int64_t weight_count(FunctionKind kind, std::int64_t inputs, std::int64_t outputs);
// Empty when the shape is within treevo/limits.hpp, else the problem, as
// "inputs: expected at most 65536, got 70000" (field first, for SpecError).
std::string shape_problem(FunctionKind kind, std::int64_t inputs, std::int64_t outputs);

// Outputs are clamped into [low, high] when a range is set.
struct OutputRange {
  double low;
  double high;
  bool operator==(const OutputRange&) const = default;
};

class Function {
 public:
  // Weights start at zero. A shape beyond treevo/limits.hpp throws
  // std::invalid_argument before anything is allocated.
  Function(FunctionKind kind, int inputs, int outputs);

  FunctionKind kind() const { return kind_; }
  int inputs() const { return inputs_; }
  int outputs() const { return outputs_; }

  // All weights; for linear and perceptron the row-major (outputs x inputs)
  // matrix W followed by the bias b; for axis the threshold alone.
  int num_weights() const { return static_cast<int>(weights_.size()); }
  // The weights an optimiser sees: all of them, or none when fixed.
  int num_learnable() const { return learnable_ ? num_weights() : 0; }
  std::span<const double> weights() const { return weights_; }
  // Exactly num_weights() finite values, else std::invalid_argument.
  void set_weights(std::span<const double> weights);
  void randomize(Rng& rng, double low, double high);

  // The input an axis split tests (0 for every other kind). A structural
  // choice, not a weight: set when the node is made, never by an optimiser.
  int feature() const { return feature_; }
  // 0 <= feature < inputs() on an axis function, else std::invalid_argument.
  void set_feature(int feature);

  bool learnable() const { return learnable_; }
  void set_learnable(bool learnable) { learnable_ = learnable; }

  const std::optional<OutputRange>& range() const { return range_; }
  // low <= high and both finite, else std::invalid_argument.
  void set_range(std::optional<OutputRange> range);

  std::uint64_t activations() const { return activations_; }
  void set_activations(std::uint64_t count) { activations_ = count; }

  // The flat-vector protocol: a learnable function takes its weights from the
  // front of `flat` and hands back the rest; a fixed one takes nothing.
  // The caller guarantees the length (Tree checks it once for all nodes).
  std::span<const double> take_weights(std::span<const double> flat);
  std::span<double> put_weights(std::span<double> flat) const;

  // out = f(x); counts one activation. Allocation-free.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> out) {
    evaluate(x.data(), out.data());
  }
  // The first output alone (the split value of an internal node); counts one activation.
  double evaluate_first(const Eigen::Ref<const Eigen::VectorXd>& x) { return evaluate_first(x.data()); }
  // The same value without counting.
  double first_output(const Eigen::Ref<const Eigen::VectorXd>& x) const { return first_output(x.data()); }

  // The same on raw contiguous storage (x: inputs(), out: outputs() values):
  // the activation path, free of Ref bookkeeping.
  void evaluate(const double* x, double* out);
  double evaluate_first(const double* x) {
    ++activations_;
    return first_output(x);
  }
  double first_output(const double* x) const;

 private:

  FunctionKind kind_;
  int inputs_;
  int outputs_;
  std::vector<double> weights_;
  int feature_ = 0;
  bool learnable_ = true;
  std::optional<OutputRange> range_;
  std::uint64_t activations_ = 0;
};

}  // namespace treevo
