#pragma once
// Acting for an episode loop (Policy.actor, play_steps): a box action goes
// into one array the actor keeps and returns again while nothing else holds
// it, so a step allocates nothing; if the caller or the env kept the previous
// action (its reference count says so), the next one goes into a fresh array.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "observation.hpp"
#include "treevo/policy.hpp"

namespace treevo::bindings {

namespace py = pybind11;

// The action for one observation: an int for a discrete space; for a box, a
// float64 array: `*reusable` again while nothing else holds it, else a new one.
// A policy acts on finite observations only: a NaN would send the tree down an
// arbitrary branch (every comparison false) without a word. ValueError in Python.
template <class Array>
void check_finite(const Array& obs, int inputs) {
  const auto* values = obs.data();
  for (int i = 0; i < inputs; ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument("observation[" + std::to_string(i) + "] is " +
                                  (std::isnan(values[i]) ? "nan" : values[i] > 0 ? "inf" : "-inf") +
                                  ": a policy acts on finite observations only");
}

template <class Array>
py::object act_on(Policy& policy, const Array& obs, py::array_t<double>* reusable = nullptr) {
  check_observation(obs, policy.tree().inputs());
  check_finite(obs, policy.tree().inputs());
  if (policy.action_space().is_discrete()) return py::int_(policy.act_discrete(obs.data()));
  const int outputs = policy.action_space().tree_outputs();
  if (reusable == nullptr) {
    py::array_t<double> action(outputs);
    policy.act_box(obs.data(), action.mutable_data());
    return action;
  }
  if (reusable->ref_count() > 1) *reusable = py::array_t<double>(outputs);
  policy.act_box(obs.data(), reusable->mutable_data());
  return *reusable;
}

class Actor {
 public:
  explicit Actor(std::shared_ptr<Policy> policy) : policy_(std::move(policy)) {
    if (!policy_->action_space().is_discrete()) action_ = py::array_t<double>(policy_->action_space().tree_outputs());
  }

  // Any observation: a numpy array is read in place, anything else converted once.
  py::object operator()(const py::handle& obs) {
    if (py::isinstance<py::array>(obs)) return act(py::reinterpret_borrow<py::array>(obs));
    const py::array converted = Float64Array::ensure(obs);  // lists, scalars
    if (!converted)
      throw std::invalid_argument("the observation must be an array of numbers, got " +
                                  std::string(py::str(py::type::of(obs).attr("__name__"))));
    return act(converted);
  }

 private:
  py::object act(const py::array& obs) {
    return with_observation(obs, [this](const auto& array) { return act_on(*policy_, array, &action_); });
  }

  std::shared_ptr<Policy> policy_;
  py::array_t<double> action_;
};

}  // namespace treevo::bindings
