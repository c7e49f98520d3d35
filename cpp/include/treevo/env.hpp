#pragma once
// The interface of treevo's native environments (C++ re-implementations of
// Gymnasium's reference dynamics), shared by native rollouts, the Python
// bindings and the treevo-eval tool.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "treevo/action_space.hpp"

namespace treevo {

struct StepResult {
  double reward = 0.0;
  bool terminated = false;  // a terminal state of the task (not the time limit)
};

class Env {
 public:
  virtual ~Env() = default;

  // The Gymnasium id it mirrors, e.g. "CartPole-v1" (registered as "treevo/CartPole-v1").
  virtual std::string_view id() const = 0;
  virtual int observation_dim() const = 0;
  virtual ActionSpace action_space() const = 0;
  // The registered time limit (Gymnasium's max_episode_steps); callers truncate there.
  virtual int max_episode_steps() const = 0;
  virtual std::optional<double> reward_threshold() const = 0;

  // Starts an episode from a state drawn with treevo::Rng(seed); writes the observation.
  virtual void reset(std::uint64_t seed, double* obs) = 0;
  // One step. Discrete envs read action[0] as the action index; box envs read
  // action_space().tree_outputs() values. Writes the next observation.
  virtual StepResult step(const double* action, double* obs) = 0;

  // The full simulator state (for starting anywhere, e.g. from Gymnasium's state).
  virtual std::vector<double> get_state() const = 0;
  virtual void set_state(std::span<const double> state, double* obs) = 0;

  virtual std::unique_ptr<Env> clone() const = 0;
};

// "CartPole-v1" or "treevo/CartPole-v1"; std::invalid_argument naming the known ids otherwise.
std::unique_ptr<Env> make_env(std::string_view id);
// The id without the "treevo/" namespace the Python package registers the native envs under.
std::string_view without_namespace(std::string_view id);
std::vector<std::string> native_env_ids();

}  // namespace treevo
