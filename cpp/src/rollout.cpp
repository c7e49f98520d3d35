#include "treevo/rollout.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

namespace treevo {

namespace {

// Observation and action storage, allocated once per caller (or per thread)
// and reused for every episode, so the step loop allocates nothing.
struct Buffers {
  explicit Buffers(const Policy& policy)
      : obs(static_cast<std::size_t>(policy.tree().inputs())),
        seen(obs.size()),
        action(static_cast<std::size_t>(std::max(1, policy.action_space().tree_outputs()))) {}

  std::vector<double> obs;  // the env's float64 observation
  std::vector<float> seen;  // what the policy acts on
  std::vector<double> action;
};

// The policy sees the observation rounded to float32: Gymnasium's envs, and
// the treevo/ Gymnasium wrappers of the native ones, hand agents float32
// arrays, so acting on the same values takes the same decisions as the
// step-by-step Python path, and as training on Gymnasium's own env did.
const float* agent_view(Buffers& buffers) {
  std::transform(buffers.obs.begin(), buffers.obs.end(), buffers.seen.begin(),
                 [](double x) { return static_cast<float>(x); });
  return buffers.seen.data();
}

// A NaN or infinite input would send the tree down an arbitrary branch (every
// comparison false) or make the action NaN: the env is broken, so say so.
void check_finite_observation(const float* seen, std::size_t n, int steps) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(seen[i]))
      throw std::invalid_argument("observation[" + std::to_string(i) + "] is " +
                                  (std::isnan(seen[i]) ? "nan" : seen[i] > 0 ? "inf" : "-inf") + " after step " +
                                  std::to_string(steps) + ": an env must return finite observations");
}

// "treevo/CartPole-v1: the episode [of individual 3] on seed 7: <what>".
std::invalid_argument episode_failure(const Env& env, std::optional<Eigen::Index> individual, std::uint64_t seed,
                                      const std::invalid_argument& what) {
  return std::invalid_argument(std::string(env.id()) + ": the episode " +
                               (individual ? "of individual " + std::to_string(*individual) + " " : "") + "on seed " +
                               std::to_string(seed) + ": " + what.what());
}

// The episode loop itself; the caller has checked the policy against the env
// and capped `limit`.
EpisodeResult play(Policy& policy, Env& env, std::uint64_t seed, int limit, Buffers& buffers,
                   ObservationSums observed = {nullptr, 0}, const RewardShaping& shaping = {}) {
  EpisodeResult result;
  double* obs = buffers.obs.data();
  double* action = buffers.action.data();
  const ActionSpace& space = policy.action_space();
  const bool discrete = space.is_discrete();
  env.reset(seed, obs);
  while (result.steps < limit) {
    const float* seen = agent_view(buffers);
    check_finite_observation(seen, buffers.seen.size(), result.steps);
    observed.add(seen);
    // env.hpp: a discrete env reads the index into its actions (start, start
    // + 1, ...) from action[0]; check_compatible made the starts equal.
    if (discrete)
      action[0] = static_cast<double>(policy.act_discrete(seen) - space.start());
    else
      policy.act_box(seen, action);
    const StepResult step = env.step(action, obs);
    ++result.steps;
    result.ret += shape_reward(step.reward, shaping);
    result.raw_ret += step.reward;
    if (step.terminated) break;
  }
  return result;
}

void check_shaping(const RewardShaping& shaping) {
  if (!(shaping.clip >= 0.0 && std::isfinite(shaping.clip)))
    throw std::invalid_argument("a reward clip must be a finite bound >= 0 (0: no clip), got " +
                                std::to_string(shaping.clip));
}

void check_finite(const Eigen::Ref<const WeightMatrix>& population) {
  for (Eigen::Index r = 0; r < population.rows(); ++r)
    for (Eigen::Index c = 0; c < population.cols(); ++c)
      if (!std::isfinite(population(r, c)))
        throw std::invalid_argument("population[" + std::to_string(r) + "][" + std::to_string(c) + "] is " +
                                    std::to_string(population(r, c)) + ": weights must be finite");
}

std::string describe(const ActionSpace& s) {
  return s.is_discrete() ? "the discrete actions " + std::to_string(s.start()) + ".." +
                               std::to_string(s.start() + s.n() - 1)
                         : "a box of " + std::to_string(s.tree_outputs()) + " values";
}

void check_inputs(const Tree& tree, const Env& env, const std::string& what) {
  if (tree.inputs() != env.observation_dim())
    throw std::invalid_argument(what + " for " + std::string(env.id()) + " must take " +
                                std::to_string(env.observation_dim()) + " observation values; this tree takes " +
                                std::to_string(tree.inputs()));
}

int thread_count(int requested, Eigen::Index rows) {
  if (requested < 0)
    throw std::invalid_argument("threads must be >= 0 (0: one per hardware thread), got " +
                                std::to_string(requested));
  const int available =
      requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return static_cast<int>(std::min<Eigen::Index>(available, std::max<Eigen::Index>(rows, 1)));
}

}  // namespace

RewardShaping reward_shaping(std::string_view name) {
  if (name == "none") return {};
  if (name == "clip") return {.clip = 1.0};
  if (name == "bipedal") return {.drop_falls = true};
  throw std::invalid_argument("unknown shaping \"" + std::string(name) + "\": expected \"none\", \"clip\" or \"bipedal\"");
}

std::vector<std::uint64_t> held_out_seeds(std::uint64_t seed, int episodes) {
  if (episodes < 0) throw std::invalid_argument("episodes must be >= 0, got " + std::to_string(episodes));
  if (seed > std::numeric_limits<std::uint64_t>::max() - kHeldOutSeedBase - static_cast<std::uint64_t>(episodes))
    throw std::invalid_argument("seed " + std::to_string(seed) + " is too large: the held-out seeds 2^31 + seed + i " +
                                "must fit in 64 bits");
  std::vector<std::uint64_t> seeds;
  seeds.reserve(static_cast<std::size_t>(episodes));
  for (int i = 0; i < episodes; ++i) seeds.push_back(kHeldOutSeedBase + seed + static_cast<std::uint64_t>(i));
  return seeds;
}

int episode_limit(const Env& env, int max_steps) {
  if (max_steps < 1) throw std::invalid_argument("max_steps must be >= 1, got " + std::to_string(max_steps));
  const int registered = env.max_episode_steps();
  return registered > 0 ? std::min(max_steps, registered) : max_steps;
}

void check_compatible(const Tree& tree, const Env& env) {
  check_inputs(tree, env, "a tree");
  const ActionSpace space = env.action_space();
  if (tree.outputs() != space.tree_outputs())
    throw std::invalid_argument("a tree for " + std::string(env.id()) + " must have " +
                                std::to_string(space.tree_outputs()) + " outputs to act in " + describe(space) +
                                "; this tree has " + std::to_string(tree.outputs()));
}

void check_compatible(const Policy& policy, const Env& env) {
  check_inputs(policy.tree(), env, "a policy");
  const ActionSpace space = env.action_space();
  const ActionSpace& own = policy.action_space();
  if (own.is_discrete() != space.is_discrete() || own.tree_outputs() != space.tree_outputs() ||
      own.start() != space.start())
    throw std::invalid_argument("a policy for " + std::string(env.id()) + " must act in " + describe(space) +
                                "; this policy acts in " + describe(own));
}

EpisodeResult run_episode(Policy& policy, Env& env, std::uint64_t seed, int max_steps) {
  check_compatible(policy, env);
  const int limit = episode_limit(env, max_steps);
  Buffers buffers(policy);
  try {
    return play(policy, env, seed, limit, buffers);
  } catch (const std::invalid_argument& e) {
    throw episode_failure(env, std::nullopt, seed, e);
  }
}

std::vector<EpisodeResult> run_episodes(Policy& policy, Env& env, std::span<const std::uint64_t> seeds,
                                        int max_steps, const RewardShaping& shaping) {
  check_compatible(policy, env);
  check_shaping(shaping);
  const int limit = episode_limit(env, max_steps);
  Buffers buffers(policy);
  std::vector<EpisodeResult> out;
  out.reserve(seeds.size());
  for (const std::uint64_t seed : seeds) {
    try {
      out.push_back(play(policy, env, seed, limit, buffers, {nullptr, 0}, shaping));
    } catch (const std::invalid_argument& e) {
      throw episode_failure(env, std::nullopt, seed, e);
    }
  }
  return out;
}

PopulationResult evaluate_population(const Tree& tree, const Env& env,
                                     const Eigen::Ref<const WeightMatrix>& population,
                                     std::span<const std::uint64_t> seeds, int max_steps, int threads,
                                     std::span<double> observations, const RewardShaping& shaping) {
  // Every check happens here, before any thread starts, so a bad call fails
  // with one clear message and workers can only fail on the unexpected.
  if (seeds.empty()) throw std::invalid_argument("a population evaluation needs at least one episode seed");
  if (population.cols() != tree.num_weights())
    throw std::invalid_argument("the population has " + std::to_string(population.cols()) +
                                " weights per individual, the tree has " + std::to_string(tree.num_weights()));
  check_finite(population);
  check_compatible(tree, env);
  check_shaping(shaping);
  const std::size_t sums_size = 1 + 2 * static_cast<std::size_t>(tree.inputs());
  const std::size_t episodes = static_cast<std::size_t>(population.rows()) * seeds.size();
  if (!observations.empty() && observations.size() != episodes * sums_size)
    throw std::invalid_argument("observation sums need " + std::to_string(sums_size) + " values (count, sums, "
                                "sums of squares) for each of " + std::to_string(episodes) + " episodes, got " +
                                std::to_string(observations.size()));
  const ActionSpace space = env.action_space();
  const int limit = episode_limit(env, max_steps);
  const Eigen::Index rows = population.rows();
  const int workers = thread_count(threads, rows);

  const auto columns = static_cast<Eigen::Index>(seeds.size());
  PopulationResult result{EpisodeMatrix<double>(rows, columns), EpisodeMatrix<std::int64_t>(rows, columns),
                          EpisodeMatrix<double>(rows, columns)};
  // Individuals go to whichever worker is free; each writes only its own
  // individuals' entries, so the order of work never changes a result.
  std::atomic<Eigen::Index> next{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));

  const auto work = [&](int slot) {
    try {
      Policy policy(std::make_shared<Tree>(tree), space);
      const std::unique_ptr<Env> own_env = env.clone();
      Buffers buffers(policy);
      for (Eigen::Index i = next++; i < rows && !failed; i = next++) {
        policy.tree().set_weights(std::span<const double>(population.data() + i * population.outerStride(),
                                                          static_cast<std::size_t>(population.cols())));
        for (Eigen::Index k = 0; k < columns; ++k) {
          // Each episode its own sums, so that no total depends on which thread ran what.
          const std::size_t episode_index = static_cast<std::size_t>(i) * seeds.size() + static_cast<std::size_t>(k);
          const ObservationSums observed(
              observations.empty() ? nullptr : observations.data() + episode_index * sums_size, tree.inputs());
          const std::uint64_t seed = seeds[static_cast<std::size_t>(k)];
          EpisodeResult episode;
          try {
            episode = play(policy, *own_env, seed, limit, buffers, observed, shaping);
          } catch (const std::invalid_argument& e) {
            throw episode_failure(env, i, seed, e);
          }
          result.returns(i, k) = episode.ret;
          result.lengths(i, k) = episode.steps;
          result.raw_returns(i, k) = episode.raw_ret;
        }
      }
    } catch (...) {
      errors[static_cast<std::size_t>(slot)] = std::current_exception();
      failed = true;
    }
  };

  // The calling thread is one of the workers. If the system refuses a
  // thread, the ones running still finish every individual.
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int slot = 1; slot < workers; ++slot) {
    try {
      pool.emplace_back(work, slot);
    } catch (const std::system_error&) {
      break;
    }
  }
  work(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
  return result;
}

}  // namespace treevo
