// treevo._core.native_rollouts / native_population: whole episodes on the
// native environments in C++ (treevo/rollout.hpp), with the GIL released.
#include "treevo/rollout.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace treevo::bindings {

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using Returns = py::array_t<double>;
using Steps = py::array_t<std::int64_t>;

// None: the env's own time limit (episode_limit caps anything larger).
int step_limit(std::optional<int> max_steps) { return max_steps.value_or(std::numeric_limits<int>::max()); }

using OptionalOut = std::optional<py::array_t<double, py::array::c_style>>;

// raw_returns: a writable float64 array of `episodes` values for the env's own returns, or none.
void check_raw_returns(const OptionalOut& raw_returns, py::ssize_t episodes, const char* shape) {
  if (raw_returns && (!raw_returns->writeable() || raw_returns->size() != episodes))
    throw std::invalid_argument(std::string("raw_returns must be a writable float64 array of ") + shape + " values");
}

std::pair<Returns, Steps> rollouts(Policy& policy, Env& env, const std::vector<std::uint64_t>& seeds,
                                   std::optional<int> max_steps, const std::string& shaping = "none",
                                   OptionalOut raw_returns = std::nullopt) {
  const RewardShaping shaped = reward_shaping(shaping);
  check_raw_returns(raw_returns, static_cast<py::ssize_t>(seeds.size()), "(seeds,)");
  std::vector<EpisodeResult> episodes;
  {
    py::gil_scoped_release release;
    episodes = run_episodes(policy, env, seeds, step_limit(max_steps), shaped);
  }
  Returns returns(static_cast<py::ssize_t>(episodes.size()));
  Steps steps(static_cast<py::ssize_t>(episodes.size()));
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    returns.mutable_data()[i] = episodes[i].ret;
    steps.mutable_data()[i] = episodes[i].steps;
    if (raw_returns) raw_returns->mutable_data()[i] = episodes[i].raw_ret;
  }
  return {returns, steps};
}

std::pair<Returns, Steps> population(const Tree& tree, const std::string& env_id,
                                     const py::array_t<double, py::array::c_style | py::array::forcecast>& weights,
                                     const std::vector<std::uint64_t>& seeds, std::optional<int> max_steps,
                                     int threads, OptionalOut observations, const std::string& shaping,
                                     OptionalOut raw_returns) {
  const RewardShaping shaped = reward_shaping(shaping);
  if (weights.ndim() != 2)
    throw std::invalid_argument("the population must be a 2-D array (individuals, num_weights), got shape " +
                                std::string(py::str(py::tuple(weights.attr("shape")))));
  // Copied while the GIL is held: no Python thread can change it under the workers.
  const Tree structure(tree);
  const std::unique_ptr<Env> env = make_env(env_id);
  const Eigen::Map<const WeightMatrix> matrix(weights.data(), weights.shape(0), weights.shape(1));
  std::span<double> sums;
  if (observations) {
    const auto expected = static_cast<py::ssize_t>(weights.shape(0)) * static_cast<py::ssize_t>(seeds.size()) *
                          (1 + 2 * static_cast<py::ssize_t>(tree.inputs()));
    if (!observations->writeable() || observations->size() != expected)
      throw std::invalid_argument("observations must be a writable float64 array of (individuals, seeds, 1 + 2 * " +
                                  std::to_string(tree.inputs()) + ") values");
    sums = std::span<double>(observations->mutable_data(), static_cast<std::size_t>(expected));
  }
  check_raw_returns(raw_returns, static_cast<py::ssize_t>(weights.shape(0)) * static_cast<py::ssize_t>(seeds.size()),
                    "(individuals, seeds)");
  PopulationResult result;
  {
    py::gil_scoped_release release;
    result = evaluate_population(structure, *env, matrix, seeds, step_limit(max_steps), threads, sums, shaped);
  }
  if (raw_returns) std::copy_n(result.raw_returns.data(), result.raw_returns.size(), raw_returns->mutable_data());
  const std::vector<py::ssize_t> shape{result.returns.rows(), result.returns.cols()};
  Returns returns(shape);
  Steps lengths(shape);
  std::copy_n(result.returns.data(), result.returns.size(), returns.mutable_data());
  std::copy_n(result.lengths.data(), result.lengths.size(), lengths.mutable_data());
  return {returns, lengths};
}

}  // namespace

void init_rollout(py::module_& m) {
  py::class_<RewardShaping>(m, "RewardShaping", R"doc(
A shaping env.shaping names, read once: "none" leaves a step's reward, "clip"
clips it into [-1, 1], "bipedal" makes a fall's -100 a 0. ValueError for another
name. Called as play_steps' shaping hook, (reward, terminated, obs) -> the shaped
reward; play_steps applies it in C++ without the call.
)doc")
      .def(py::init(&reward_shaping), "name"_a)
      .def(
          "__call__",
          [](const RewardShaping& shaping, double reward, const py::object&, const py::object&) {
            return shape_reward(reward, shaping);
          },
          "reward"_a, "terminated"_a, "obs"_a);
  m.attr("HELD_OUT_SEED_BASE") = kHeldOutSeedBase;
  m.def("held_out_seeds", &held_out_seeds, "seed"_a, "episodes"_a, R"doc(
The seeds of a held-out evaluation (treevo eval, treevo-eval): HELD_OUT_SEED_BASE
(2**31) + seed + i for episode i. Training seeds stay below HELD_OUT_SEED_BASE.
ValueError for episodes < 0 or a seed whose seeds would pass 2**64 - 1.
)doc");
  m.def(
      "native_rollouts",
      [](Policy& policy, const std::string& env_id, const std::vector<std::uint64_t>& seeds,
         std::optional<int> max_steps) { return rollouts(policy, *make_env(env_id), seeds, max_steps); },
      "policy"_a, "env_id"_a, "seeds"_a, "max_steps"_a = py::none(), R"doc(
Episodes of `policy` on the native environment `env_id` ("treevo/CartPole-v1"
or "CartPole-v1"), one per seed, run entirely in C++ with the GIL released.

Returns (returns, lengths): float64 and int64 arrays, one entry per seed, in
seed order. Each episode starts from env.reset(seed) and runs until the env
terminates or `max_steps` steps (None: the env's time limit; never beyond it):
the numbers of the step-by-step Python loop (NativeEnv.reset(seed), then
step(policy.act(obs)) summing rewards), bit for bit. The policy acts with its
own tree, so its activation counts grow as with Policy.act; do not change the
tree from another thread meanwhile. ValueError when the policy does not fit
the env (observation width, action space) or max_steps < 1.
)doc");
  m.def(
      "native_rollouts",
      [](const std::shared_ptr<Tree>& tree, const std::string& env_id, const std::vector<std::uint64_t>& seeds,
         std::optional<int> max_steps, const std::string& shaping, OptionalOut raw_returns) {
        const std::unique_ptr<Env> env = make_env(env_id);
        check_compatible(*tree, *env);
        Policy policy(tree, env->action_space());
        return rollouts(policy, *env, seeds, max_steps, shaping, raw_returns);
      },
      "tree"_a, "env_id"_a, "seeds"_a, "max_steps"_a = py::none(), "shaping"_a = "none",
      "raw_returns"_a = py::none(),
      "native_rollouts with a bare tree, acting in the env's own action space; `shaping` and\n"
      "`raw_returns` (one value per seed) as for native_population.");
  m.def("native_population", &population, "tree"_a, "env_id"_a, "population"_a, "seeds"_a,
        "max_steps"_a = py::none(), "threads"_a = 0, "observations"_a = py::none(), "shaping"_a = "none",
        "raw_returns"_a = py::none(), R"doc(
Episodes of a population of weight vectors on the native environment `env_id`,
in C++ on a thread pool with the GIL released: treevo.runner's Episodes for a
treevo/ environment.

`tree` gives the structure (it is copied, never changed); row i of
`population` (n, tree.num_weights) is individual i's flat weight vector. Every
individual plays every seed in `seeds` (at least one) for at most `max_steps`
steps (None: the env's time limit; never beyond it), acting in the env's action
space.

Returns (returns, lengths), (individuals, seeds) arrays of float64 and int64:
row i is what native_rollouts gives with individual i's weights, bit for
bit. `threads`:
0 for one per hardware thread; the results never depend on it.
`observations`, if given, a C-contiguous float64 array of (individuals, seeds,
1 + 2 * inputs) values, gets each episode's observation sums added: count, the
sum of each input and the sum of its squares, over the observations acted on.
`shaping` (env.shaping's names: "none", "clip", "bipedal"; RewardShaping)
shapes each step's reward summed into `returns`; `raw_returns`, if given, a
C-contiguous float64 array of (individuals, seeds), gets the env's own returns.
ValueError for
a wrong population shape, a non-finite weight (naming its row and column), no
seeds, an unknown shaping, or a tree that does not fit the env.
)doc");
}

}  // namespace treevo::bindings
