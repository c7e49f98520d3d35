#include "treevo/function.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "treevo/json_text.hpp"
#include "treevo/limits.hpp"

namespace treevo {

namespace {

void require_finite(std::span<const double> xs, const char* what) {
  for (std::size_t i = 0; i < xs.size(); ++i)
    if (!std::isfinite(xs[i]))
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) + "] is not finite (" +
                                  std::to_string(xs[i]) + ")");
}

}  // namespace

std::string_view to_string(FunctionKind kind) {
  switch (kind) {
    case FunctionKind::constant: return "constant";
    case FunctionKind::linear: return "linear";
    case FunctionKind::perceptron: return "perceptron";
    case FunctionKind::axis: return "axis";
  }
  return "?";
}

FunctionKind parse_function_kind(std::string_view name) {
  if (name == "constant") return FunctionKind::constant;
  if (name == "linear") return FunctionKind::linear;
  if (name == "perceptron") return FunctionKind::perceptron;
  if (name == "axis") return FunctionKind::axis;
  throw std::invalid_argument("unknown function kind \"" + excerpt(name) +
                              "\": expected \"constant\", \"linear\", \"perceptron\" or \"axis\"");
}

std::int64_t weight_count(FunctionKind kind, std::int64_t inputs, std::int64_t outputs) {
  // Callers bound inputs and outputs first (shape_problem), so this cannot overflow.
  if (kind == FunctionKind::axis) return outputs;  // a threshold per output; shape_problem allows one
  return kind == FunctionKind::constant ? outputs : outputs * (inputs + 1);
}

std::string shape_problem(FunctionKind kind, std::int64_t inputs, std::int64_t outputs) {
  const auto range = [](const char* field, std::int64_t value, std::int64_t max) {
    if (value >= 1 && value <= max) return std::string();
    return std::string(field) + ": expected " + (value < 1 ? "at least 1" : "at most " + std::to_string(max)) +
           ", got " + std::to_string(value);
  };
  if (auto problem = range("inputs", inputs, kMaxInputs); !problem.empty()) return problem;
  if (auto problem = range("outputs", outputs, kMaxOutputs); !problem.empty()) return problem;
  if (kind == FunctionKind::axis && outputs != 1)
    return "outputs: expected 1 (an axis split has one threshold), got " + std::to_string(outputs);
  const std::int64_t count = weight_count(kind, inputs, outputs);
  if (count > kMaxFunctionWeights)
    return "weights: expected at most " + std::to_string(kMaxFunctionWeights) + " weights in a node, got " +
           std::to_string(count) + " (a " + std::string(to_string(kind)) + " node with " + std::to_string(inputs) +
           " inputs and " + std::to_string(outputs) + " outputs)";
  return {};
}

Function::Function(FunctionKind kind, int inputs, int outputs) : kind_(kind), inputs_(inputs), outputs_(outputs) {
  if (const std::string problem = shape_problem(kind, inputs, outputs); !problem.empty())
    throw std::invalid_argument(problem);
  weights_.assign(static_cast<std::size_t>(weight_count(kind, inputs, outputs)), 0.0);
}

void Function::set_weights(std::span<const double> weights) {
  if (weights.size() != weights_.size())
    throw std::invalid_argument("a " + std::string(to_string(kind_)) + " function with " + std::to_string(inputs_) +
                                " inputs and " + std::to_string(outputs_) + " outputs has " +
                                std::to_string(weights_.size()) + " weights, got " + std::to_string(weights.size()));
  require_finite(weights, "weights");
  std::copy(weights.begin(), weights.end(), weights_.begin());
}

void Function::set_feature(int feature) {
  if (kind_ != FunctionKind::axis)
    throw std::invalid_argument("only an axis split tests a feature, this is a " + std::string(to_string(kind_)) +
                                " function");
  if (feature < 0 || feature >= inputs_)
    throw std::invalid_argument("feature: expected an input index from 0 to " + std::to_string(inputs_ - 1) +
                                ", got " + std::to_string(feature));
  feature_ = feature;
}

void Function::randomize(Rng& rng, double low, double high) {
  for (double& w : weights_) w = rng.uniform(low, high);
}

void Function::set_range(std::optional<OutputRange> range) {
  if (range && !(std::isfinite(range->low) && std::isfinite(range->high) && range->low <= range->high))
    throw std::invalid_argument("an output range needs finite low <= high, got [" + std::to_string(range->low) +
                                ", " + std::to_string(range->high) + "]");
  range_ = range;
}

std::span<const double> Function::take_weights(std::span<const double> flat) {
  if (!learnable_) return flat;
  std::copy_n(flat.begin(), weights_.size(), weights_.begin());
  return flat.subspan(weights_.size());
}

std::span<double> Function::put_weights(std::span<double> flat) const {
  if (!learnable_) return flat;
  std::copy(weights_.begin(), weights_.end(), flat.begin());
  return flat.subspan(weights_.size());
}

void Function::evaluate(const double* x, double* out) {
  ++activations_;
  Eigen::Map<Eigen::VectorXd> y(out, outputs_);
  if (kind_ == FunctionKind::axis) {
    out[0] = x[feature_] - weights_[0];
  } else if (kind_ == FunctionKind::constant) {
    y = Eigen::Map<const Eigen::VectorXd>(weights_.data(), outputs_);
  } else {
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Eigen::Map<const RowMajor> w(weights_.data(), outputs_, inputs_);
    // Bias first, then accumulate: a GEMV into preallocated storage, no temporary.
    y = Eigen::Map<const Eigen::VectorXd>(weights_.data() + static_cast<std::ptrdiff_t>(outputs_) * inputs_, outputs_);
    y.noalias() += w * Eigen::Map<const Eigen::VectorXd>(x, inputs_);
    // Scalar std::exp: on SSE2-only builds it measured faster than Eigen's packet exp for a few outputs.
    if (kind_ == FunctionKind::perceptron)
      for (int o = 0; o < outputs_; ++o) out[o] = 1.0 / (1.0 + std::exp(-out[o]));
  }
  if (range_) y = y.cwiseMax(range_->low).cwiseMin(range_->high);
}

double Function::first_output(const double* x) const {
  double value;
  if (kind_ == FunctionKind::axis) {
    value = x[feature_] - weights_[0];
  } else if (kind_ == FunctionKind::constant) {
    value = weights_[0];
  } else {
    value = Eigen::Map<const Eigen::VectorXd>(weights_.data(), inputs_).dot(Eigen::Map<const Eigen::VectorXd>(x, inputs_)) +
            weights_[static_cast<std::size_t>(outputs_) * static_cast<std::size_t>(inputs_)];
    if (kind_ == FunctionKind::perceptron) value = 1.0 / (1.0 + std::exp(-value));
  }
  if (range_) value = std::clamp(value, range_->low, range_->high);
  return value;
}

}  // namespace treevo
