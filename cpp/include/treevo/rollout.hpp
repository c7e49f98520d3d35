#pragma once
// Whole episodes of a tree policy on a native environment, with no Python per
// step: one policy on many seeds, and a population of weight vectors on a
// small thread pool. The fast path behind treevo._core.native_rollouts /
// native_population and the treevo-eval tool.
//
// The episode loop is the one of python/treevo/envs.py's run_episode (thesis
// Algorithm 5): reset with the seed, act until the env terminates or the step
// limit is reached, and sum the rewards in step order, so both paths give the
// same numbers for the same seeds. The policy acts on the observation rounded
// to float32, the dtype Gymnasium's envs (and the treevo/ wrappers) give agents.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "treevo/env.hpp"
#include "treevo/policy.hpp"
#include "treevo/tree.hpp"

namespace treevo {

// Sums over the observations a policy acted on, laid out as one vector
// [count, sum of x_0..x_{n-1}, sum of x_0^2..x_{n-1}^2]: the statistics of an
// observation normaliser, added up across episodes, threads and processes.
class ObservationSums {
 public:
  // `sums` points to 1 + 2 * dim doubles (or is null: nothing is recorded).
  ObservationSums(double* sums, int dim) : sums_(sums), dim_(static_cast<std::size_t>(dim)) {}
  template <class Scalar>
  void add(const Scalar* x) const {
    if (sums_ == nullptr) return;
    sums_[0] += 1.0;
    for (std::size_t i = 0; i < dim_; ++i) {
      const double v = static_cast<double>(x[i]);
      sums_[1 + i] += v;
      sums_[1 + dim_ + i] += v * v;
    }
  }

 private:
  double* sums_;
  std::size_t dim_;
};

struct EpisodeResult {
  double ret = 0.0;        // the summed reward, each step's shaped when a shaping is given
  std::int64_t steps = 0;  // steps taken
  double raw_ret = 0.0;    // the env's own summed reward
};

// Fitness shaping, in training only: what an episode's `ret` sums; `raw_ret`
// keeps the env's own rewards.
struct RewardShaping {
  double clip = 0.0;        // > 0: each step's reward clipped into [-clip, clip]
  bool drop_falls = false;  // a step's reward of exactly -100 (a walker's fall) counts 0
};

// The shapings env.shaping names: "none"; "clip", rewards in [-1, 1] (as ARS
// trains on BipedalWalker: a fall's -100 costs one bad step, not a walk);
// "bipedal", no -100 for a fall (the thesis, 4.3.2: with it, standing still is
// the safest policy). std::invalid_argument for any other name.
RewardShaping reward_shaping(std::string_view name);

inline double shape_reward(double reward, const RewardShaping& shaping) {
  if (shaping.drop_falls && reward == -100.0) return 0.0;
  return shaping.clip > 0.0 ? std::clamp(reward, -shaping.clip, shaping.clip) : reward;
}

// Held-out evaluation seeds (treevo-eval and Python's `treevo eval`): episode
// i of an evaluation with `seed` plays seed kHeldOutSeedBase + seed + i.
// Training seeds stay below kHeldOutSeedBase, so an evaluation never replays
// an episode a run trained on. std::invalid_argument for episodes < 0 or a
// seed whose seeds would pass 2^64 - 1.
inline constexpr std::uint64_t kHeldOutSeedBase = std::uint64_t{1} << 31;
std::vector<std::uint64_t> held_out_seeds(std::uint64_t seed, int episodes);

// max_steps, but never beyond the env's registered time limit (Python's
// envs.episode_limit). std::invalid_argument when max_steps < 1.
int episode_limit(const Env& env, int max_steps);

// std::invalid_argument unless the policy fits the env: the observation width,
// the kind of action space, the number of leaf outputs and, for discrete
// spaces, the first action. Box bounds may differ: the policy decodes into its
// own bounds, as the Python path does.
void check_compatible(const Policy& policy, const Env& env);
// For a bare tree that is to act in env.action_space(): the observation width
// and the number of leaf outputs.
void check_compatible(const Tree& tree, const Env& env);

// One episode from env.reset(seed), at most episode_limit(env, max_steps)
// steps. Acts with the policy's own tree, so its activation counts grow as
// they do through Policy.act.
EpisodeResult run_episode(Policy& policy, Env& env, std::uint64_t seed, int max_steps);

// run_episode for each seed in turn; `shaping` as for evaluate_population.
std::vector<EpisodeResult> run_episodes(Policy& policy, Env& env, std::span<const std::uint64_t> seeds,
                                        int max_steps, const RewardShaping& shaping = {});

// One individual per row, one weight per column (the tree's flat layout).
using WeightMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One individual per row, one episode seed per column.
template <class T>
using EpisodeMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct PopulationResult {
  EpisodeMatrix<double> returns;        // each episode's summed (shaped) reward
  EpisodeMatrix<std::int64_t> lengths;  // each episode's env steps
  EpisodeMatrix<double> raw_returns;    // each episode's summed reward as the env gave it
};

// Every row of `population` loaded into `tree`'s structure and run on every
// seed, acting in env.action_space(): the episodes of python/treevo/runner.py's
// Episodes, played in C++. Individuals are spread over `threads` threads (0: one per
// hardware thread), each with its own copy of the tree and clone of the env,
// so an individual's result depends only on its weights and the seeds, never
// on the thread count. Neither `tree` nor `env` is modified.
// std::invalid_argument for no seeds, a column count other than
// tree.num_weights(), a non-finite weight (naming its row and column), a
// negative thread count, or a tree that does not fit the env.
// `observations`, if given, holds the ObservationSums of each episode
// (individual-major, 1 + 2 * tree.inputs() values each), which get the sums of
// every observation acted on added to them. `shaping` shapes each step's
// reward summed into `returns` (raw_returns keep the env's own); its clip must
// be finite and >= 0.
PopulationResult evaluate_population(const Tree& tree, const Env& env,
                                     const Eigen::Ref<const WeightMatrix>& population,
                                     std::span<const std::uint64_t> seeds, int max_steps, int threads = 0,
                                     std::span<double> observations = {}, const RewardShaping& shaping = {});

}  // namespace treevo
