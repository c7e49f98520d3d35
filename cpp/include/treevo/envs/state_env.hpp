#pragma once
// What every native environment shares: a fixed-size float64 state (the one
// Gymnasium keeps in env.unwrapped.state), reading and writing it, the id and
// clone(). An environment derives from StateEnv<Itself, StateSize> and supplies
// kId, observe(obs) (the observation of state_) and its dynamics.
#include <algorithm>
#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "treevo/env.hpp"

namespace treevo {

template <class Derived, std::size_t StateSize>
class StateEnv : public Env {
 public:
  std::string_view id() const override { return Derived::kId; }

  std::vector<double> get_state() const override { return {state_.begin(), state_.end()}; }

  // std::invalid_argument, naming the env, unless `state` has StateSize values.
  void set_state(std::span<const double> state, double* obs) override {
    if (state.size() != StateSize)
      throw std::invalid_argument(std::string(Derived::kId) + ": a state has " + std::to_string(StateSize) +
                                  " values, got " + std::to_string(state.size()));
    std::copy(state.begin(), state.end(), state_.begin());
    derived().observe(obs);
  }

  std::unique_ptr<Env> clone() const override { return std::make_unique<Derived>(derived()); }

 protected:
  std::array<double, StateSize> state_{};

 private:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

}  // namespace treevo
