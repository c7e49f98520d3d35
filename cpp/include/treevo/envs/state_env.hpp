#pragma once
// What every native environment shares: a fixed-size float64 state (the one
// Gymnasium keeps in env.unwrapped.state), reading and writing it, clone(), and
// every Env override. An environment derives from StateEnv<Itself, StateSize>
// and supplies only its constants and dynamics:
//   static constexpr EnvTraits kTraits   its Gymnasium registration;
//   void start(Rng& rng)                 draws the start state into state_;
//   StepResult advance(const double* a)  one step of state_ under action a;
//   void observe(double* obs) const      optional: the observation of state_,
//                                        state_ itself unless it declares one.
// They may be private with `friend StateEnv;`.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "treevo/env.hpp"
#include "treevo/rng.hpp"

namespace treevo {

// An environment's registered constants, which the Env accessors report.
struct EnvTraits {
  std::string_view id;
  int observation_dim = 0;
  // Discrete(discrete_actions) when positive; otherwise a one-dimensional Box [box_low, box_high].
  int discrete_actions = 0;
  double box_low = 0.0;
  double box_high = 0.0;
  int max_episode_steps = 0;
  std::optional<double> reward_threshold;
};

template <class Derived, std::size_t StateSize>
class StateEnv : public Env {
 public:
  std::string_view id() const override { return Derived::kTraits.id; }
  int observation_dim() const override { return Derived::kTraits.observation_dim; }
  ActionSpace action_space() const override {
    constexpr EnvTraits traits = Derived::kTraits;
    if constexpr (traits.discrete_actions > 0)
      return ActionSpace::discrete(traits.discrete_actions);
    else
      return ActionSpace::box({traits.box_low}, {traits.box_high});
  }
  int max_episode_steps() const override { return Derived::kTraits.max_episode_steps; }
  std::optional<double> reward_threshold() const override { return Derived::kTraits.reward_threshold; }

  void reset(std::uint64_t seed, double* obs) override {
    Rng rng(seed);
    derived().start(rng);
    derived().observe(obs);
  }

  StepResult step(const double* action, double* obs) override {
    const StepResult result = derived().advance(action);
    derived().observe(obs);
    return result;
  }

  std::vector<double> get_state() const override { return {state_.begin(), state_.end()}; }

  // std::invalid_argument, naming the env, unless `state` has StateSize values.
  void set_state(std::span<const double> state, double* obs) override {
    if (state.size() != StateSize)
      throw std::invalid_argument(std::string(Derived::kTraits.id) + ": a state has " + std::to_string(StateSize) +
                                  " values, got " + std::to_string(state.size()));
    std::copy(state.begin(), state.end(), state_.begin());
    derived().observe(obs);
  }

  std::unique_ptr<Env> clone() const override { return std::make_unique<Derived>(derived()); }

 protected:
  // The default observation, hidden by a Derived::observe of its own.
  void observe(double* obs) const { std::copy(state_.begin(), state_.end(), obs); }

  std::array<double, StateSize> state_{};

 private:
  Derived& derived() { return static_cast<Derived&>(*this); }
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

}  // namespace treevo
