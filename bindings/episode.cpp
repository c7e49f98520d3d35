// treevo._core.play_steps: the step loop of an episode on a Python
// (Gymnasium) env, run in C++ so that the interpreter runs only the env's own
// step: envs.run_episode (Algorithm 5) resets the env and calls this.
#include <pybind11/pybind11.h>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "actor.hpp"
#include "treevo/policy.hpp"
#include "treevo/rollout.hpp"

namespace treevo::bindings {

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

double as_reward(PyObject* reward) {
  const double value = PyFloat_AsDouble(reward);  // float, int, numpy scalars: anything with __float__
  if (value == -1.0 && PyErr_Occurred()) throw py::error_already_set();
  return value;
}

bool as_flag(PyObject* flag) {
  const int value = PyObject_IsTrue(flag);
  if (value < 0) throw py::error_already_set();
  return value != 0;
}

// (shaped return, steps, raw return). Rewards are summed in double in step
// order, whatever their type (a float32 reward would otherwise keep a Python
// sum in float32 under numpy's promotion rules).
std::tuple<double, int, double> play_steps(const std::shared_ptr<Policy>& policy, const py::object& step,
                                           const py::object& obs, int max_steps, const py::object& shaping,
                                           const py::object& on_step,
                                           std::optional<py::array_t<double, py::array::c_style>> observations) {
  const int inputs = policy->tree().inputs();
  if (observations && (!observations->writeable() || observations->size() != 1 + 2 * inputs))
    throw std::invalid_argument("observations must be a writable float64 array of 1 + 2 * " + std::to_string(inputs) +
                                " values");
  const ObservationSums observed(observations ? observations->mutable_data() : nullptr, inputs);
  Actor act(policy);
  // A named shaping (RewardShaping) is applied here; any other hook is called per step.
  const std::optional<RewardShaping> named =
      py::isinstance<RewardShaping>(shaping) ? std::optional(shaping.cast<RewardShaping>()) : std::nullopt;
  const bool hooked_shaping = !shaping.is_none() && !named, hooked = !on_step.is_none();
  py::object observation = obs;
  double raw = 0.0, total = 0.0;
  int steps = 0;
  while (steps < max_steps) {
    py::object action;
    try {
      action = act(observation);  // checks the observation (shape, finite), so recording can read it
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) + " (after step " + std::to_string(steps) + ")");
    }
    if (observations) {
      const py::array array = py::isinstance<py::array>(observation) ? py::reinterpret_borrow<py::array>(observation)
                                                                      : py::array(Float64Array::ensure(observation));
      with_observation(array, [&](const auto& values) { observed.add(values.data()); });
    }
    const py::object result = step(action);
    PyObject* items = result.ptr();
    if (!PyTuple_Check(items) || PyTuple_GET_SIZE(items) != 5)
      throw py::type_error("env.step must return (observation, reward, terminated, truncated, info), got " +
                           std::string(py::repr(result)));
    observation = py::reinterpret_borrow<py::object>(PyTuple_GET_ITEM(items, 0));
    const double reward = as_reward(PyTuple_GET_ITEM(items, 1));
    const bool terminated = as_flag(PyTuple_GET_ITEM(items, 2));
    const bool truncated = as_flag(PyTuple_GET_ITEM(items, 3));
    ++steps;
    raw += reward;
    if (named)
      total += shape_reward(reward, *named);
    else
      total += hooked_shaping ? shaping(py::handle(PyTuple_GET_ITEM(items, 1)),
                                        py::handle(PyTuple_GET_ITEM(items, 2)), observation)
                                    .cast<double>()
                              : reward;
    if (hooked) on_step();
    if (terminated || truncated) break;
  }
  return {total, steps, raw};
}

}  // namespace

void init_episode(py::module_& m) {
  m.def("play_steps", &play_steps, "policy"_a, "step"_a, "obs"_a, "max_steps"_a, "shaping"_a = py::none(),
        "on_step"_a = py::none(), "observations"_a = py::none(), R"doc(
Steps an env from observation ``obs`` until it terminates, truncates or has
taken ``max_steps`` steps, acting with ``policy`` (as ``Policy.actor`` does).
``step`` is the env's step function; ``shaping(reward, terminated, obs)``, if
given, gives the shaped reward of each step (a RewardShaping is applied without
a Python call), and ``on_step()`` is called after
each step. Returns (shaped return, steps, raw return); without shaping the two
returns are equal. ``observations``, if given (float64, 1 + 2 * inputs values),
gets the observation sums of the episode added: count, each input's sum and
the sum of its squares, over the observations acted on.
)doc");
}

}  // namespace treevo::bindings
