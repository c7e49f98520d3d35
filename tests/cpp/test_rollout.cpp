#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "eigen_assertions.hpp"
#include "random_trees.hpp"
#include "spec_builders.hpp"
#include "treevo/rollout.hpp"

namespace treevo {
namespace {

using testing::constant_leaf;
using testing::grow_random_tree;
using testing::split_spec;

// A point pushed left or right (discrete: action 0 / 1; box: a force in
// [-1, 1]): reward 1 - |x|, terminated once |x| > 1 unless `endless`. Small
// enough to reason about, so the rollout loop is tested without the real envs.
class WalkEnv final : public Env {
 public:
  WalkEnv(bool box, int limit, bool endless = false) : box_(box), limit_(limit), endless_(endless) {}

  std::string_view id() const override { return "Walk-v0"; }
  int observation_dim() const override { return 2; }
  ActionSpace action_space() const override {
    return box_ ? ActionSpace::box({-1.0}, {1.0}) : ActionSpace::discrete(2);
  }
  int max_episode_steps() const override { return limit_; }
  std::optional<double> reward_threshold() const override { return std::nullopt; }

  void reset(std::uint64_t seed, double* obs) override {
    Rng rng(seed);
    x_ = rng.uniform(-0.5, 0.5);
    v_ = rng.uniform(-0.05, 0.05);
    write(obs);
  }
  StepResult step(const double* action, double* obs) override {
    ++steps_taken;
    v_ += 0.02 * (box_ ? action[0] : (action[0] == 1.0 ? 1.0 : -1.0));
    x_ += v_;
    write(obs);
    return {1.0 - std::abs(x_), !endless_ && std::abs(x_) > 1.0};
  }
  std::vector<double> get_state() const override { return {x_, v_}; }
  void set_state(std::span<const double> state, double* obs) override {
    x_ = state[0];
    v_ = state[1];
    write(obs);
  }
  std::unique_ptr<Env> clone() const override { return std::make_unique<WalkEnv>(*this); }

  std::int64_t steps_taken = 0;  // over the env's lifetime, to see what a rollout did

 private:
  void write(double* obs) const {
    obs[0] = x_;
    obs[1] = v_;
  }

  bool box_;
  int limit_;
  bool endless_;
  double x_ = 0.0;
  double v_ = 0.0;
};

// Observes (0.1, 0) once; the reward is the action taken.
class ProbeEnv final : public Env {
 public:
  std::string_view id() const override { return "Probe-v0"; }
  int observation_dim() const override { return 2; }
  ActionSpace action_space() const override { return ActionSpace::discrete(2); }
  int max_episode_steps() const override { return 10; }
  std::optional<double> reward_threshold() const override { return std::nullopt; }
  void reset(std::uint64_t, double* obs) override { set_state({}, obs); }
  StepResult step(const double* action, double* obs) override {
    set_state({}, obs);
    return {action[0], true};
  }
  std::vector<double> get_state() const override { return {}; }
  void set_state(std::span<const double>, double* obs) override {
    obs[0] = 0.1;
    obs[1] = 0.0;
  }
  std::unique_ptr<Env> clone() const override { return std::make_unique<ProbeEnv>(*this); }
};

Policy random_policy(const WalkEnv& env, std::uint64_t seed, int nodes = 7) {
  const ActionSpace space = env.action_space();
  auto tree = std::make_shared<Tree>(grow_random_tree(2, space.tree_outputs(), FunctionKind::perceptron, nodes, seed));
  return Policy(std::move(tree), space);
}

// Always pushes right: leaves [-1, 1] within a few dozen steps.
Policy push_right() {
  return Policy(std::make_shared<Tree>(Tree::from_spec(constant_leaf(2, {0.0, 1.0}))), ActionSpace::discrete(2));
}

std::vector<std::uint64_t> some_seeds(std::size_t n) {
  std::vector<std::uint64_t> seeds;
  for (std::size_t i = 0; i < n; ++i) seeds.push_back(1000 + 7919 * i);
  return seeds;
}

WeightMatrix random_population(int rows, int cols, std::uint64_t seed) {
  Rng rng(seed);
  WeightMatrix population(rows, cols);
  for (double& w : population.reshaped()) w = rng.uniform(-2.0, 2.0);
  return population;
}

TEST(Rollout, EpisodeLimitCapsAtTheRegisteredTimeLimit) {
  const WalkEnv env(false, 60);
  EXPECT_EQ(episode_limit(env, 1000), 60);
  EXPECT_EQ(episode_limit(env, 60), 60);
  EXPECT_EQ(episode_limit(env, 7), 7);
  EXPECT_THROW(episode_limit(env, 0), std::invalid_argument);
}

TEST(Rollout, HeldOutSeedsStartAtTheBaseAndNeverPassSixtyFourBits) {
  EXPECT_EQ(held_out_seeds(0, 3),
            (std::vector<std::uint64_t>{kHeldOutSeedBase, kHeldOutSeedBase + 1, kHeldOutSeedBase + 2}));
  EXPECT_EQ(held_out_seeds(5, 1), std::vector<std::uint64_t>{kHeldOutSeedBase + 5});
  EXPECT_TRUE(held_out_seeds(7, 0).empty());
  const std::uint64_t last = std::numeric_limits<std::uint64_t>::max() - kHeldOutSeedBase - 2;
  EXPECT_EQ(held_out_seeds(last, 2).back(), std::numeric_limits<std::uint64_t>::max() - 1);
  EXPECT_THROW(held_out_seeds(last + 1, 2), std::invalid_argument);
  EXPECT_THROW(held_out_seeds(0, -1), std::invalid_argument);
}

TEST(Rollout, AnEndlessEpisodeRunsToTheCappedLimit) {
  WalkEnv env(false, 60, /*endless=*/true);
  Policy policy = random_policy(env, 1);
  EXPECT_EQ(run_episode(policy, env, 3, 1000).steps, 60);
  EXPECT_EQ(run_episode(policy, env, 3, 25).steps, 25);
  EXPECT_EQ(run_episode(policy, env, 3, 1).steps, 1);
  EXPECT_EQ(env.steps_taken, 60 + 25 + 1);
}

TEST(Rollout, AnEpisodeEndsWhenTheEnvTerminates) {
  WalkEnv env(false, 500);
  Policy policy = push_right();
  const EpisodeResult episode = run_episode(policy, env, 11, 1000);
  EXPECT_GT(episode.steps, 1);
  EXPECT_LT(episode.steps, 500);
  EXPECT_GT(env.get_state()[0], 1.0);
}

// The loop of python/treevo/envs.py's run_episode, written out step by step,
// acting on float32 observations as a Gymnasium agent gets them.
EpisodeResult reference_episode(Policy& policy, Env& env, std::uint64_t seed, int limit) {
  std::vector<double> obs(static_cast<std::size_t>(env.observation_dim()));
  std::vector<float> seen(obs.size());
  std::vector<double> action(static_cast<std::size_t>(policy.action_space().tree_outputs()));
  env.reset(seed, obs.data());
  EpisodeResult result;
  while (result.steps < limit) {
    for (std::size_t i = 0; i < obs.size(); ++i) seen[i] = static_cast<float>(obs[i]);
    if (policy.action_space().is_discrete())
      action[0] = static_cast<double>(policy.act_discrete(seen.data()));
    else
      policy.act_box(seen.data(), action.data());
    const StepResult step = env.step(action.data(), obs.data());
    ++result.steps;
    result.ret += step.reward;
    if (step.terminated) break;
  }
  return result;
}

TEST(Rollout, RunEpisodeIsTheStepByStepLoop) {
  for (const bool box : {false, true}) {
    for (std::uint64_t tree_seed = 0; tree_seed < 10; ++tree_seed) {
      WalkEnv env(box, 80);
      Policy policy = random_policy(env, tree_seed);
      for (const std::uint64_t seed : some_seeds(5)) {
        const EpisodeResult expected = reference_episode(policy, env, seed, 80);
        const EpisodeResult got = run_episode(policy, env, seed, 1000);
        EXPECT_EQ(got.ret, expected.ret);
        EXPECT_EQ(got.steps, expected.steps);
      }
    }
  }
}

TEST(Rollout, ThePolicyActsOnTheObservationRoundedToFloat32) {
  // float(0.1) > 0.1000000001 > 0.1: the split goes left (action 1) only on
  // the float32 view of the observation 0.1.
  const double threshold = 0.1000000001;
  ASSERT_LT(0.1, threshold);
  ASSERT_GT(static_cast<double>(0.1f), threshold);
  Policy policy(std::make_shared<Tree>(Tree::from_spec(split_spec(
                    {1.0, 0.0, -threshold}, constant_leaf(2, {0.0, 1.0}), constant_leaf(2, {1.0, 0.0})))),
                ActionSpace::discrete(2));
  ProbeEnv env;
  EXPECT_EQ(run_episode(policy, env, 0, 10).ret, 1.0);
}

TEST(Rollout, RunEpisodeCountsActivationsInThePolicysTree) {
  WalkEnv env(false, 60, /*endless=*/true);
  Policy policy = random_policy(env, 2);
  policy.tree().reset_activation_counts();
  run_episode(policy, env, 5, 1000);
  EXPECT_EQ(policy.tree().activation_counts()[0], 60u);  // the root, once per step
}

TEST(Rollout, OnePolicyManySeedsIsRepeatedRunEpisode) {
  for (const bool box : {false, true}) {
    WalkEnv env(box, 80);
    Policy policy = random_policy(env, 4);
    const auto seeds = some_seeds(12);
    const std::vector<EpisodeResult> episodes = run_episodes(policy, env, seeds, 1000);
    ASSERT_EQ(episodes.size(), seeds.size());
    WalkEnv fresh(box, 80);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      const EpisodeResult one = run_episode(policy, fresh, seeds[i], 1000);
      EXPECT_EQ(episodes[i].ret, one.ret);
      EXPECT_EQ(episodes[i].steps, one.steps);
    }
  }
}

TEST(Rollout, RunEpisodesRejectsAPolicyThatDoesNotFitTheEnv) {
  WalkEnv discrete(false, 50);
  WalkEnv box(true, 50);
  Policy three_inputs(std::make_shared<Tree>(Tree::from_spec(constant_leaf(3, {0.0, 1.0}))), ActionSpace::discrete(2));
  EXPECT_THROW(run_episode(three_inputs, discrete, 0, 10), std::invalid_argument);
  Policy box_policy = random_policy(box, 0);
  EXPECT_THROW(run_episode(box_policy, discrete, 0, 10), std::invalid_argument);
  Policy discrete_policy = random_policy(discrete, 0);
  EXPECT_THROW(run_episode(discrete_policy, box, 0, 10), std::invalid_argument);
  Policy from_one(discrete_policy.shared_tree(), ActionSpace::discrete(2, 1));  // actions 1, 2: not the env's
  EXPECT_THROW(run_episode(from_one, discrete, 0, 10), std::invalid_argument);
}

TEST(Rollout, PopulationEpisodesAreTheEpisodesOfRunEpisodes) {
  for (const bool box : {false, true}) {
    const WalkEnv env(box, 80);
    Policy policy = random_policy(env, 9);
    const WeightMatrix population = random_population(6, policy.tree().num_weights(), 3);
    const auto seeds = some_seeds(9);
    const PopulationResult result = evaluate_population(policy.tree(), env, population, seeds, 1000, 2);
    for (Eigen::Index r = 0; r < population.rows(); ++r) {
      policy.tree().set_weights(std::span<const double>(population.row(r).data(), population.cols()));
      WalkEnv fresh(box, 80);
      const std::vector<EpisodeResult> episodes = run_episodes(policy, fresh, seeds, 1000);
      ASSERT_EQ(result.returns.cols(), static_cast<Eigen::Index>(seeds.size()));
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        EXPECT_EQ(result.returns(r, static_cast<Eigen::Index>(k)), episodes[k].ret);
        EXPECT_EQ(result.lengths(r, static_cast<Eigen::Index>(k)), episodes[k].steps);
      }
    }
  }
}

TEST(Rollout, PopulationResultsDoNotDependOnTheThreadCount) {
  const WalkEnv env(false, 120);
  const Tree tree = grow_random_tree(2, 2, FunctionKind::linear, 9, 21);
  const WeightMatrix population = random_population(23, tree.num_weights(), 8);
  const auto seeds = some_seeds(4);
  const PopulationResult serial = evaluate_population(tree, env, population, seeds, 1000, 1);
  for (const int threads : {0, 2, 3, 8, 64}) {
    const PopulationResult parallel = evaluate_population(tree, env, population, seeds, 1000, threads);
    EXPECT_EQ(parallel.returns, serial.returns) << threads << " threads";
    EXPECT_EQ(parallel.lengths, serial.lengths) << threads << " threads";
  }
}

TEST(Rollout, PopulationEvaluationLeavesTheTreeAndEnvAlone) {
  const WalkEnv env(false, 50);
  const Tree tree = grow_random_tree(2, 2, FunctionKind::perceptron, 5, 1);
  const Eigen::VectorXd weights = tree.get_weights();
  const auto counts = tree.activation_counts();
  evaluate_population(tree, env, random_population(5, tree.num_weights(), 2), some_seeds(3), 1000, 2);
  EXPECT_EIGEN_EQ(tree.get_weights(), weights);
  EXPECT_EQ(tree.activation_counts(), counts);
  EXPECT_EQ(env.steps_taken, 0);
}

TEST(Rollout, PopulationCapsEpisodesAtMaxSteps) {
  const WalkEnv env(false, 60, /*endless=*/true);
  const Tree tree = grow_random_tree(2, 2, FunctionKind::perceptron, 3, 1);
  const WeightMatrix population = random_population(4, tree.num_weights(), 5);
  const auto seeds = some_seeds(3);
  for (const auto& [max_steps, expected] : {std::pair{1000, 60}, std::pair{60, 60}, std::pair{17, 17}}) {
    const PopulationResult result = evaluate_population(tree, env, population, seeds, max_steps, 2);
    EXPECT_TRUE((result.lengths.array() == expected).all()) << max_steps;
  }
}

TEST(Rollout, AShapingShapesEachStepAndKeepsTheRawReturns) {
  const WalkEnv env(true, 200, /*endless=*/true);  // 1 - |x| falls far below -1 as the point drifts off
  const Tree tree = grow_random_tree(2, 1, FunctionKind::linear, 3, 4);
  const WeightMatrix population = random_population(6, tree.num_weights(), 7);
  const auto seeds = some_seeds(3);
  const PopulationResult plain = evaluate_population(tree, env, population, seeds, 1000, 2);
  EXPECT_EQ(plain.raw_returns, plain.returns);
  const PopulationResult clipped = evaluate_population(tree, env, population, seeds, 1000, 2, {}, {.clip = 0.5});
  EXPECT_EQ(clipped.raw_returns, plain.returns);
  EXPECT_EQ(clipped.lengths, plain.lengths);
  EXPECT_TRUE((clipped.returns.array().abs() <= 0.5 * clipped.lengths.cast<double>().array()).all());
  EXPECT_TRUE((clipped.returns.array() != plain.returns.array()).any());
  Policy policy(std::make_shared<Tree>(tree), env.action_space());  // one individual, the episode by episode path
  policy.tree().set_weights(std::span<const double>(population.row(2).data(), population.cols()));
  WalkEnv fresh(true, 200, /*endless=*/true);
  const std::vector<EpisodeResult> episodes = run_episodes(policy, fresh, seeds, 1000, {.clip = 0.5});
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    EXPECT_EQ(episodes[k].ret, clipped.returns(2, static_cast<Eigen::Index>(k)));
    EXPECT_EQ(episodes[k].raw_ret, clipped.raw_returns(2, static_cast<Eigen::Index>(k)));
  }
  EXPECT_THROW(run_episodes(policy, fresh, seeds, 1000, {.clip = -1.0}), std::invalid_argument);
  for (const double bad : {-1.0, std::numeric_limits<double>::infinity(), std::nan("")})
    EXPECT_THROW(evaluate_population(tree, env, population, seeds, 1000, 2, {}, {.clip = bad}), std::invalid_argument)
        << bad;
}

TEST(Rollout, TheNamedShapingsClipOrDropAFallAndNothingElse) {
  const RewardShaping none = reward_shaping("none"), clip = reward_shaping("clip"), bipedal = reward_shaping("bipedal");
  EXPECT_EQ(shape_reward(-100.0, none), -100.0);
  EXPECT_EQ(shape_reward(-100.0, clip), -1.0);
  EXPECT_EQ(shape_reward(3.5, clip), 1.0);
  EXPECT_EQ(shape_reward(0.25, clip), 0.25);
  EXPECT_EQ(shape_reward(-100.0, bipedal), 0.0);
  EXPECT_EQ(shape_reward(-99.5, bipedal), -99.5);
  EXPECT_EQ(shape_reward(3.5, bipedal), 3.5);
  EXPECT_THROW(reward_shaping("lunar"), std::invalid_argument);
}

TEST(Rollout, AnEmptyPopulationHasNoResults) {
  const WalkEnv env(false, 50);
  const Tree tree = grow_random_tree(2, 2, FunctionKind::perceptron, 3, 1);
  const PopulationResult result =
      evaluate_population(tree, env, WeightMatrix(0, tree.num_weights()), some_seeds(2), 100, 4);
  EXPECT_EQ(result.returns.rows(), 0);
  EXPECT_EQ(result.lengths.rows(), 0);
}

std::string population_error(const Tree& tree, const Env& env, const WeightMatrix& population,
                             const std::vector<std::uint64_t>& seeds, int max_steps, int threads) {
  try {
    evaluate_population(tree, env, population, seeds, max_steps, threads);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Rollout, PopulationRejectsBadArgumentsWithClearMessages) {
  const WalkEnv env(false, 50);
  const Tree tree = grow_random_tree(2, 2, FunctionKind::perceptron, 3, 1);
  const int n = tree.num_weights();
  WeightMatrix population = random_population(3, n, 1);
  const auto seeds = some_seeds(2);

  EXPECT_NE(population_error(tree, env, random_population(3, n + 1, 1), seeds, 10, 1).find("weights per individual"),
            std::string::npos);
  EXPECT_NE(population_error(tree, env, population, {}, 10, 1).find("at least one episode seed"), std::string::npos);
  EXPECT_NE(population_error(tree, env, population, seeds, 10, -1).find("threads"), std::string::npos);
  EXPECT_NE(population_error(tree, env, population, seeds, 0, 1).find("max_steps"), std::string::npos);
  population(2, 1) = std::nan("");
  EXPECT_NE(population_error(tree, env, population, seeds, 10, 1).find("population[2][1]"), std::string::npos);

  const Tree wide = grow_random_tree(3, 2, FunctionKind::perceptron, 3, 1);
  EXPECT_NE(population_error(wide, env, random_population(1, wide.num_weights(), 1), seeds, 10, 1)
                .find("observation values"),
            std::string::npos);
}

// Observes (0.1, 0) until step `bad_after`, then (0.1, `bad`): an env gone wrong.
class BrokenEnv final : public Env {
 public:
  BrokenEnv(double bad, int bad_after) : bad_(bad), bad_after_(bad_after) {}
  std::string_view id() const override { return "Broken-v0"; }
  int observation_dim() const override { return 2; }
  ActionSpace action_space() const override { return ActionSpace::discrete(2); }
  int max_episode_steps() const override { return 100; }
  std::optional<double> reward_threshold() const override { return std::nullopt; }
  void reset(std::uint64_t, double* obs) override {
    steps_ = 0;
    write(obs);
  }
  StepResult step(const double*, double* obs) override {
    ++steps_;
    write(obs);
    return {1.0, false};
  }
  std::vector<double> get_state() const override { return {}; }
  void set_state(std::span<const double>, double* obs) override { write(obs); }
  std::unique_ptr<Env> clone() const override { return std::make_unique<BrokenEnv>(*this); }

 private:
  void write(double* obs) const {
    obs[0] = 0.1;
    obs[1] = steps_ >= bad_after_ ? bad_ : 0.0;
  }
  double bad_;
  int bad_after_;
  int steps_ = 0;
};

std::string episode_error(Policy& policy, Env& env) {
  try {
    run_episode(policy, env, 3, 100);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Rollout, ANonFiniteObservationIsAnErrorNamingTheEnvTheSeedAndTheStep) {
  Policy policy = push_right();
  BrokenEnv nan_env(std::nan(""), 5);
  EXPECT_EQ(episode_error(policy, nan_env),
            "Broken-v0: the episode on seed 3: observation[1] is nan after step 5: an env must return finite "
            "observations");
  BrokenEnv inf_env(-std::numeric_limits<double>::infinity(), 0);
  EXPECT_NE(episode_error(policy, inf_env).find("observation[1] is -inf after step 0"), std::string::npos);
  // A double beyond float's range is infinite as the policy sees it (float32).
  BrokenEnv huge_env(1e300, 2);
  EXPECT_NE(episode_error(policy, huge_env).find("observation[1] is inf after step 2"), std::string::npos);

  const Tree tree = grow_random_tree(2, 2, FunctionKind::perceptron, 3, 1);
  EXPECT_EQ(population_error(tree, nan_env, random_population(3, tree.num_weights(), 1), {11, 12}, 100, 1),
            "Broken-v0: the episode of individual 0 on seed 11: observation[1] is nan after step 5: an env must "
            "return finite observations");
}

}  // namespace
}  // namespace treevo
