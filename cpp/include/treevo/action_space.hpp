#pragma once
// Turning a leaf output into an environment action (thesis Algorithm 6), in
// one place for the Python package and the C++ evaluator.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "treevo/value.hpp"

namespace treevo {

class ActionSpace {
 public:
  enum class Type { discrete, box };

  // Actions start, ..., start + n - 1; n >= 1.
  static ActionSpace discrete(std::int64_t n, std::int64_t start = 0);
  // Finite bounds of equal length with low <= high.
  static ActionSpace box(std::vector<double> low, std::vector<double> high);

  Type type() const { return type_; }
  bool is_discrete() const { return type_ == Type::discrete; }
  std::int64_t n() const { return n_; }
  std::int64_t start() const { return start_; }
  const std::vector<double>& low() const { return low_; }
  const std::vector<double>& high() const { return high_; }
  // How many leaf outputs the space needs: n, or the box dimension.
  int tree_outputs() const;

  // Discrete: start + index of the largest output (the first on ties).
  std::int64_t decode_discrete(const Eigen::Ref<const Eigen::VectorXd>& output) const;
  // Box: each output clipped into [0, 1] and rescaled to [low, high].
  void decode_box(const Eigen::Ref<const Eigen::VectorXd>& output, double* action) const;

  Value to_spec() const;
  static ActionSpace from_spec(const Value& spec, const std::string& path = "action_space");

  bool operator==(const ActionSpace&) const = default;

 private:
  ActionSpace() = default;

  Type type_ = Type::discrete;
  std::int64_t n_ = 0;
  std::int64_t start_ = 0;
  std::vector<double> low_;
  std::vector<double> high_;
};

}  // namespace treevo
