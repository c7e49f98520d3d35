// treevo._core.NativeEnv: the native C++ environments (treevo/env.hpp) for
// Python. python/treevo/native_envs.py wraps them as Gymnasium envs.
#include "treevo/env.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "treevo/envs/bipedal_walker.hpp"
#include "treevo/envs/mujoco.hpp"
#include "treevo/rng.hpp"

namespace treevo::bindings {

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> new_obs(const Env& env) { return py::array_t<double>(env.observation_dim()); }

std::string shape_of(const py::array& a) { return std::string(py::str(py::tuple(a.attr("shape")))); }

// The action as the C++ env reads it: the index of a discrete action (any
// Python or NumPy integer, not a float), the values of a box action.
std::vector<double> to_action(const Env& env, const py::handle& action) {
  const ActionSpace space = env.action_space();
  if (space.is_discrete()) {
    PyObject* index = PyNumber_Index(action.ptr());
    if (index == nullptr) throw py::error_already_set();
    const auto i = py::reinterpret_steal<py::int_>(index).cast<std::int64_t>();
    if (i < space.start() || i >= space.start() + space.n())
      throw std::invalid_argument(std::string(env.id()) + ": action " + std::to_string(i) + " is not one of " +
                                  std::to_string(space.start()) + ".." +
                                  std::to_string(space.start() + space.n() - 1));
    return {static_cast<double>(i - space.start())};
  }
  const auto values = DoubleArray::ensure(action);
  if (!values) throw py::type_error(std::string(env.id()) + ": the action must be an array of numbers");
  if (values.ndim() != 1 || values.shape(0) != space.tree_outputs())
    throw std::invalid_argument(std::string(env.id()) + ": the action has shape " + shape_of(values) +
                                ", the env takes (" + std::to_string(space.tree_outputs()) + ",)");
  return {values.data(), values.data() + values.size()};
}

py::array_t<double> set_state(Env& env, const py::handle& state) {
  const auto values = DoubleArray::ensure(state);
  if (!values || values.ndim() != 1)
    throw std::invalid_argument(std::string(env.id()) + ": a state is a 1-d array of numbers");
  py::array_t<double> obs = new_obs(env);
  env.set_state({values.data(), static_cast<std::size_t>(values.size())}, obs.mutable_data());
  return obs;
}

// A table of random actions (kActionTable rows of the action's width), drawn
// before timing so the loop measures the env; a power of two, so picking a row
// is a mask rather than a division.
constexpr std::size_t kActionTable = 4096;

std::vector<double> random_actions(const Env& env, std::uint64_t seed) {
  const ActionSpace space = env.action_space();
  Rng rng(seed);
  std::vector<double> actions;
  for (std::size_t i = 0; i < kActionTable; ++i) {
    if (space.is_discrete()) {
      actions.push_back(static_cast<double>(rng.next() % static_cast<std::uint64_t>(space.n())));
    } else {
      for (std::size_t k = 0; k < space.low().size(); ++k)
        actions.push_back(rng.uniform(space.low()[k], space.high()[k]));
    }
  }
  return actions;
}

// `steps` steps with random actions, a new episode (seed + episode number) on
// termination or at the time limit; the seconds it took, resets included.
double benchmark_random_steps(Env& env, std::int64_t steps, std::uint64_t seed) {
  if (steps < 0) throw std::invalid_argument("steps must be >= 0");
  const std::vector<double> actions = random_actions(env, seed);
  const std::size_t width = actions.size() / kActionTable;
  const int limit = env.max_episode_steps();
  std::vector<double> obs(static_cast<std::size_t>(env.observation_dim()));
  py::gil_scoped_release release;
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t episode = 0;
  env.reset(seed + episode, obs.data());
  int episode_steps = 0;
  for (std::int64_t i = 0; i < steps; ++i) {
    const double* action = actions.data() + (static_cast<std::size_t>(i) & (kActionTable - 1)) * width;
    const StepResult r = env.step(action, obs.data());
    if (r.terminated || ++episode_steps == limit) {
      env.reset(seed + ++episode, obs.data());
      episode_steps = 0;
    }
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

}  // namespace

void init_envs(py::module_& m) {
  py::class_<Env, std::shared_ptr<Env>> cls(m, "NativeEnv", R"doc(
A native C++ environment with Gymnasium's reference dynamics, by id:
NativeEnv("CartPole-v1") or NativeEnv("treevo/CartPole-v1"); native_env_ids()
lists them. Observations are float64 arrays of the simulator state (Gymnasium
returns the same values as float32). There is no time limit here: stop at
max_episode_steps, as Gymnasium's TimeLimit does. For a Gymnasium env use
gymnasium.make("treevo/<id>").
)doc");
  cls.def(py::init([](const std::string& id) { return std::shared_ptr<Env>(make_env(id)); }), "id"_a);
  cls.def_property_readonly("id", [](const Env& e) { return std::string(e.id()); },
                            "The Gymnasium id it mirrors, without the treevo/ namespace.");
  cls.def_property_readonly("observation_dim", &Env::observation_dim);
  cls.def_property_readonly("action_space", &Env::action_space);
  cls.def_property_readonly("max_episode_steps", &Env::max_episode_steps, "The registered time limit.");
  cls.def_property_readonly("reward_threshold", &Env::reward_threshold, "The registered solved score, or None.");
  cls.def(
      "reset",
      [](Env& e, std::uint64_t seed) {
        py::array_t<double> obs = new_obs(e);
        e.reset(seed, obs.mutable_data());
        return obs;
      },
      "seed"_a, "Starts an episode from a state drawn with this seed; returns the observation.");
  cls.def(
      "step",
      [](Env& e, const py::handle& action) {
        const std::vector<double> a = to_action(e, action);
        py::array_t<double> obs = new_obs(e);
        const StepResult r = e.step(a.data(), obs.mutable_data());
        return py::make_tuple(obs, r.reward, r.terminated);
      },
      "action"_a,
      "One step: an integer action (discrete) or an array (box). Returns (obs, reward, terminated).");
  cls.def("get_state", [](const Env& e) { return to_array(e.get_state()); },
          "The full simulator state (e.g. CartPole's (x, x_dot, theta, theta_dot)).");
  cls.def("set_state", &set_state, "state"_a,
          "Continues from this state (as from Gymnasium's env.unwrapped.state); returns the observation.");
  cls.def("clone", [](const Env& e) { return std::shared_ptr<Env>(e.clone()); }, "An independent copy.");
  cls.def("__copy__", [](const Env& e) { return std::shared_ptr<Env>(e.clone()); });
  cls.def("__deepcopy__", [](const Env& e, const py::dict&) { return std::shared_ptr<Env>(e.clone()); }, "memo"_a);
  cls.def(py::pickle([](const Env& e) { return py::make_tuple(std::string(e.id()), to_array(e.get_state())); },
                     [](const py::tuple& t) {
                       if (t.size() != 2) throw std::invalid_argument("a pickled NativeEnv is (id, state)");
                       std::shared_ptr<Env> e = make_env(t[0].cast<std::string>());
                       set_state(*e, t[1]);
                       return e;
                     }));
  cls.def("benchmark_random_steps", &benchmark_random_steps, "steps"_a, "seed"_a = 0,
          "Seconds for `steps` steps with random actions in C++ (resets on termination and at the time limit "
          "included); for benchmarks/native_envs.py.");
  cls.def("__repr__", [](const Env& e) { return "NativeEnv('" + std::string(e.id()) + "')"; });

  m.def("native_env_ids", &native_env_ids,
        "The ids of the native environments (without the treevo/ namespace); the MuJoCo ones once libmujoco is "
        "loaded.");
  m.def("load_mujoco", &load_mujoco, "path"_a,
        "Opens libmujoco at `path` for the MuJoCo envs (treevo.native_envs does, from the installed mujoco "
        "package). RuntimeError naming the path when it cannot be opened or is another release than "
        "mujoco_required_version().");
  m.def("mujoco_loaded", &mujoco_loaded, "Whether libmujoco is loaded (the MuJoCo envs are available).");
  m.def("mujoco_required_version", &mujoco_required_version,
        "The MuJoCo release treevo is compiled against; only its libmujoco loads.");
  m.def(
      "bipedal_walker_course",
      [](std::uint64_t seed, std::string_view env_id) {
        const WalkerCourse course = bipedal_walker_course(seed, env_id);
        py::array_t<double> boxes(std::vector<py::ssize_t>{static_cast<py::ssize_t>(course.boxes.size()), 4});
        std::copy_n(course.boxes.empty() ? nullptr : course.boxes.front().data(), 4 * course.boxes.size(),
                    boxes.mutable_data());
        return py::make_tuple(to_array(course.ground_y), boxes);
      },
      "seed"_a, "env_id"_a = "BipedalWalkerHardcore-v3",
      "The course NativeEnv(env_id).reset(seed) lays, for one of the walker's ids: (ground_y, the ground's height "
      "at x = i * 14 / 30, i < 200; boxes, an (n, 4) array of the obstacles' (x_left, y_bottom, x_right, y_top) "
      "in Gymnasium's units).");
}

}  // namespace treevo::bindings
