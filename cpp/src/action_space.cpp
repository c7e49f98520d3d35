#include "treevo/action_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "treevo/limits.hpp"
#include "treevo/spec_reader.hpp"

namespace treevo {

ActionSpace ActionSpace::discrete(std::int64_t n, std::int64_t start) {
  if (n < 1) throw std::invalid_argument("a discrete action space needs n >= 1, got " + std::to_string(n));
  if (n > kMaxOutputs)
    throw std::invalid_argument("n: expected at most " + std::to_string(kMaxOutputs) + " actions, got " +
                                std::to_string(n));
  ActionSpace space;
  space.type_ = Type::discrete;
  space.n_ = n;
  space.start_ = start;
  return space;
}

ActionSpace ActionSpace::box(std::vector<double> low, std::vector<double> high) {
  if (low.empty() || low.size() != high.size())
    throw std::invalid_argument("a box action space needs low and high of the same non-zero length, got " +
                                std::to_string(low.size()) + " and " + std::to_string(high.size()));
  if (static_cast<std::int64_t>(low.size()) > kMaxOutputs)
    throw std::invalid_argument("low: expected at most " + std::to_string(kMaxOutputs) + " bounds, got " +
                                std::to_string(low.size()));
  for (std::size_t i = 0; i < low.size(); ++i) {
    if (!std::isfinite(low[i]) || !std::isfinite(high[i]))
      throw std::invalid_argument("box bound " + std::to_string(i) + " is [" + std::to_string(low[i]) + ", " +
                                  std::to_string(high[i]) + "]: leaf outputs in [0, 1] can only be rescaled "
                                  "to finite bounds");
    if (low[i] > high[i])
      throw std::invalid_argument("box bound " + std::to_string(i) + " has low " + std::to_string(low[i]) +
                                  " > high " + std::to_string(high[i]));
  }
  ActionSpace space;
  space.type_ = Type::box;
  space.low_ = std::move(low);
  space.high_ = std::move(high);
  return space;
}

int ActionSpace::tree_outputs() const {
  return is_discrete() ? static_cast<int>(n_) : static_cast<int>(low_.size());
}

std::int64_t ActionSpace::decode_discrete(const Eigen::Ref<const Eigen::VectorXd>& output) const {
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < output.size(); ++i)
    if (output[i] > output[best]) best = i;
  return start_ + best;
}

void ActionSpace::decode_box(const Eigen::Ref<const Eigen::VectorXd>& output, double* action) const {
  for (std::size_t i = 0; i < low_.size(); ++i) {
    const double unit = std::clamp(output[static_cast<Eigen::Index>(i)], 0.0, 1.0);
    action[i] = low_[i] + unit * (high_[i] - low_[i]);
  }
}

Value ActionSpace::to_spec() const {
  if (is_discrete()) {
    Value::Object out{{"type", "discrete"}, {"n", n_}};
    if (start_ != 0) out.emplace_back("start", start_);
    return Value(std::move(out));
  }
  return Value(Value::Object{{"type", "box"}, {"low", Value::numbers(low_)}, {"high", Value::numbers(high_)}});
}

ActionSpace ActionSpace::from_spec(const Value& spec, const std::string& path) {
  ObjectReader in(spec, path);
  const std::string type = in.string_choice("type", {"discrete", "box"});
  if (type == "discrete") {
    const auto n = in.integer("n", 1, kMaxOutputs);
    const auto start = in.integer_or("start", 0, std::numeric_limits<std::int64_t>::min() / 2,
                                     std::numeric_limits<std::int64_t>::max() / 2);
    in.reject_unknown();
    return discrete(n, start);
  }
  auto low = in.numbers("low");
  auto high = in.numbers("high", static_cast<long>(low.size()));
  in.reject_unknown();
  if (low.empty()) throw SpecError(join_path(path, "low"), "expected at least one bound, got none");
  if (static_cast<std::int64_t>(low.size()) > kMaxOutputs)
    throw SpecError(join_path(path, "low"), "expected at most " + std::to_string(kMaxOutputs) + " bounds, got " +
                                                std::to_string(low.size()));
  for (std::size_t i = 0; i < low.size(); ++i)
    if (low[i] > high[i])
      throw SpecError(join_path(join_path(path, "low"), i),
                      "low " + std::to_string(low[i]) + " is above high " + std::to_string(high[i]));
  return box(std::move(low), std::move(high));
}

}  // namespace treevo
