#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "treevo/env.hpp"
#include "treevo/envs/cartpole.hpp"
#include "treevo/envs/mujoco.hpp"

namespace treevo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> reset(Env& env, std::uint64_t seed) {
  std::vector<double> obs(static_cast<std::size_t>(env.observation_dim()), kNaN);
  env.reset(seed, obs.data());
  return obs;
}

// A valid action that is not always the same: index i % n, or the box's
// low + (high - low) * t for t cycling through [0, 1].
std::vector<double> some_action(const Env& env, int i) {
  const ActionSpace space = env.action_space();
  if (space.is_discrete()) return {static_cast<double>(i % space.n())};
  std::vector<double> action;
  const double t = (i % 7) / 6.0;
  for (std::size_t k = 0; k < space.low().size(); ++k)
    action.push_back(space.low()[k] + (space.high()[k] - space.low()[k]) * t);
  return action;
}

struct Trajectory {
  std::vector<std::vector<double>> obs;
  std::vector<double> rewards;
  std::vector<bool> terminated;
};

Trajectory roll(Env& env, int steps) {
  Trajectory t;
  std::vector<double> obs(static_cast<std::size_t>(env.observation_dim()));
  for (int i = 0; i < steps; ++i) {
    const StepResult r = env.step(some_action(env, i).data(), obs.data());
    t.obs.push_back(obs);
    t.rewards.push_back(r.reward);
    t.terminated.push_back(r.terminated);
  }
  return t;
}

void expect_same(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.rewards, b.rewards);
  EXPECT_EQ(a.terminated, b.terminated);
}

constexpr const char* kWalker = "BipedalWalker-v3";  // native only when built with Box2D
constexpr const char* kHardcore = "BipedalWalkerHardcore-v3";
constexpr const char* kHalfHardcore = "BipedalWalkerHardcoreHalf-v3";  // treevo's course between the two

bool has_walker() {
  const std::vector<std::string> ids = native_env_ids();
  return std::find(ids.begin(), ids.end(), kWalker) != ids.end();
}

// The envs whose whole state is a vector (all but the Box2D walker on its three courses).
std::vector<std::string> state_env_ids() {
  std::vector<std::string> ids = native_env_ids();
  std::erase(ids, kWalker);
  std::erase(ids, kHardcore);
  std::erase(ids, kHalfHardcore);
  return ids;
}

std::string test_name(const testing::TestParamInfo<std::string>& param) {
  std::string name;
  for (char c : param.param) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

class EveryEnv : public testing::TestWithParam<std::string> {};
class EveryStateEnv : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(NativeEnvs, EveryEnv, testing::ValuesIn(native_env_ids()), test_name);
INSTANTIATE_TEST_SUITE_P(NativeEnvs, EveryStateEnv, testing::ValuesIn(state_env_ids()), test_name);

TEST_P(EveryEnv, MakeEnvAcceptsTheIdWithAndWithoutTheNamespace) {
  EXPECT_EQ(make_env(GetParam())->id(), GetParam());
  EXPECT_EQ(make_env("treevo/" + GetParam())->id(), GetParam());
}

TEST_P(EveryEnv, ResetIsDeterministicPerSeed) {
  auto env = make_env(GetParam());
  const std::vector<double> first = reset(*env, 42);
  roll(*env, 10);
  EXPECT_EQ(reset(*env, 42), first);
  EXPECT_NE(reset(*env, 43), first);
  for (double v : first) EXPECT_TRUE(std::isfinite(v));
}

TEST_P(EveryEnv, SameSeedSameEpisode) {
  auto a = make_env(GetParam());
  auto b = make_env(GetParam());
  reset(*a, 7);
  reset(*b, 7);
  expect_same(roll(*a, 50), roll(*b, 50));
}

TEST_P(EveryStateEnv, StateRoundTrips) {
  auto env = make_env(GetParam());
  reset(*env, 3);
  roll(*env, 5);
  const std::vector<double> state = env->get_state();
  std::vector<double> obs(static_cast<std::size_t>(env->observation_dim()));
  env->step(some_action(*env, 1).data(), obs.data());

  auto other = make_env(GetParam());
  std::vector<double> set_obs(obs.size(), kNaN);
  other->set_state(state, set_obs.data());
  EXPECT_EQ(other->get_state(), state);
  // Stepping from the restored state repeats what the original did from it.
  env->set_state(state, obs.data());
  EXPECT_EQ(obs, set_obs);
  expect_same(roll(*env, 30), roll(*other, 30));
}

TEST_P(EveryStateEnv, SetStateRejectsTheWrongSize) {
  auto env = make_env(GetParam());
  std::vector<double> obs(static_cast<std::size_t>(env->observation_dim()));
  std::vector<double> state = env->get_state();
  state.push_back(0.0);
  EXPECT_THROW(env->set_state(state, obs.data()), std::invalid_argument);
  state.resize(1);
  EXPECT_THROW(env->set_state(state, obs.data()), std::invalid_argument);
}

TEST_P(EveryStateEnv, CloneIsIndependent) {
  auto env = make_env(GetParam());
  reset(*env, 11);
  roll(*env, 3);
  const std::vector<double> state = env->get_state();
  std::unique_ptr<Env> copy = env->clone();
  EXPECT_EQ(copy->id(), env->id());
  EXPECT_EQ(copy->get_state(), state);

  const Trajectory from_copy = roll(*copy, 20);
  EXPECT_EQ(env->get_state(), state);  // stepping the clone left the original alone
  expect_same(roll(*env, 20), from_copy);
  reset(*copy, 99);
  EXPECT_NE(copy->get_state(), env->get_state());
}

TEST_P(EveryEnv, MetadataIsConsistent) {
  auto env = make_env(GetParam());
  EXPECT_GT(env->observation_dim(), 0);
  EXPECT_GT(env->max_episode_steps(), 0);
  EXPECT_GE(env->action_space().tree_outputs(), 1);
}

TEST(MakeEnv, UnknownIdNamesItAndTheKnownIds) {
  for (const std::string id : {"CartPole-v0", "gymnasium/CartPole-v1", "treevo/", "", "cartpole-v1"}) {
    try {
      make_env(id);
      ADD_FAILURE() << id << " was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("\"" + id + "\""), std::string::npos) << message;
      EXPECT_NE(message.find("CartPoleSwingUp-v1"), std::string::npos) << message;
    }
  }
}

TEST(NativeEnvIds, ListsTheSixEnvsAndTheWalkersWithBox2D) {
  std::vector<std::string> expected{"CartPole-v1",    "Acrobot-v1", "MountainCar-v0", "MountainCarContinuous-v0",
                                    "Pendulum-v1", "CartPoleSwingUp-v1"};
  if (has_walker()) expected.insert(expected.end(), {kWalker, kHardcore, kHalfHardcore});
  if (mujoco_loaded())
    for (std::string_view id : mujoco_env_ids()) expected.emplace_back(id);
  EXPECT_EQ(native_env_ids(), expected);
}

TEST(Metadata, MatchesGymnasiumsRegistration) {
  struct Expected {
    const char* id;
    int obs_dim;
    bool discrete;
    int outputs;
    int steps;
    std::optional<double> threshold;
  };
  for (const Expected& e : {Expected{"CartPole-v1", 4, true, 2, 500, 475.0},
                            Expected{"Acrobot-v1", 6, true, 3, 500, -100.0},
                            Expected{"MountainCar-v0", 2, true, 3, 200, -110.0},
                            Expected{"MountainCarContinuous-v0", 2, false, 1, 999, 90.0},
                            Expected{"Pendulum-v1", 3, false, 1, 200, std::nullopt},
                            Expected{"CartPoleSwingUp-v1", 5, true, 2, 500, 400.0}}) {
    auto env = make_env(e.id);
    EXPECT_EQ(env->observation_dim(), e.obs_dim) << e.id;
    EXPECT_EQ(env->action_space().is_discrete(), e.discrete) << e.id;
    EXPECT_EQ(env->action_space().tree_outputs(), e.outputs) << e.id;
    EXPECT_EQ(env->max_episode_steps(), e.steps) << e.id;
    EXPECT_EQ(env->reward_threshold(), e.threshold) << e.id;
  }
  EXPECT_EQ(make_env("Pendulum-v1")->action_space(), ActionSpace::box({-2.0}, {2.0}));
  EXPECT_EQ(make_env("MountainCarContinuous-v0")->action_space(), ActionSpace::box({-1.0}, {1.0}));
}

TEST(DiscreteEnvs, RejectActionsOutsideTheSpace) {
  for (const char* id : {"CartPole-v1", "Acrobot-v1", "MountainCar-v0", "CartPoleSwingUp-v1"}) {
    auto env = make_env(id);
    std::vector<double> obs = reset(*env, 0);
    const double n = static_cast<double>(env->action_space().n());
    for (double bad : {-1.0, n, 0.5, kNaN}) EXPECT_THROW(env->step(&bad, obs.data()), std::invalid_argument) << id;
  }
}

// Reset distributions: Gymnasium's bounds.
TEST(Reset, DrawsFromGymnasiumsDistributions) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    auto cartpole = make_env("CartPole-v1");
    reset(*cartpole, seed);
    for (double v : cartpole->get_state()) EXPECT_LE(std::abs(v), 0.05);

    auto acrobot = make_env("Acrobot-v1");
    reset(*acrobot, seed);
    for (double v : acrobot->get_state()) {
      EXPECT_LE(std::abs(v), 0.1);
      EXPECT_EQ(static_cast<double>(static_cast<float>(v)), v);  // Gymnasium's float32 reset state
    }

    for (const char* id : {"MountainCar-v0", "MountainCarContinuous-v0"}) {
      auto car = make_env(id);
      reset(*car, seed);
      const std::vector<double> s = car->get_state();
      EXPECT_GE(s[0], -0.6);
      EXPECT_LT(s[0], -0.4);
      EXPECT_EQ(s[1], 0.0);
    }

    auto pendulum = make_env("Pendulum-v1");
    reset(*pendulum, seed);
    const std::vector<double> p = pendulum->get_state();
    EXPECT_LE(std::abs(p[0]), std::numbers::pi);
    EXPECT_LE(std::abs(p[1]), 1.0);

    auto swingup = make_env("CartPoleSwingUp-v1");
    const std::vector<double> obs = reset(*swingup, seed);
    const std::vector<double> s = swingup->get_state();
    EXPECT_LE(std::abs(s[2] - std::numbers::pi), 0.05);  // hanging down
    EXPECT_LT(obs[2], -0.99);                            // cos theta
    EXPECT_EQ(obs[3], std::sin(s[2]));
  }
}

// One step worked by hand: from rest, a push right of 10 N gives
// thetaacc = -(10 / 1.1) / (0.5 (4/3 - 0.1 / 1.1)) = -600/41 and
// xacc = 10 / 1.1 + 0.05 (600/41) / 1.1 = 400/41, so after tau = 0.02 s the
// velocities are 8/41 and -12/41 and the positions are still 0.
TEST(CartPole, OneStepByHand) {
  CartPole env;
  std::vector<double> obs(4);
  env.set_state(std::vector<double>{0.0, 0.0, 0.0, 0.0}, obs.data());
  const double right = 1.0;
  const StepResult r = env.step(&right, obs.data());
  EXPECT_EQ(obs[0], 0.0);
  EXPECT_NEAR(obs[1], 8.0 / 41.0, 1e-12);
  EXPECT_EQ(obs[2], 0.0);
  EXPECT_NEAR(obs[3], -12.0 / 41.0, 1e-12);
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(env.get_state(), obs);
}

TEST(CartPole, TerminatesAtTheTrackEndAndTheAngleLimitThenPaysNothing) {
  const double threshold = 12 * 2 * std::numbers::pi / 360;
  const double right = 1.0, left = 0.0;
  CartPole env;
  std::vector<double> obs(4);
  env.set_state(std::vector<double>{2.39, 1.0, 0.0, 0.0}, obs.data());  // x passes 2.4 this step
  StepResult r = env.step(&right, obs.data());
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1.0);  // the terminating step is rewarded
  r = env.step(&right, obs.data());
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);  // Gymnasium's reward for steps after termination

  env.set_state(std::vector<double>{-2.39, -1.0, 0.0, 0.0}, obs.data());
  r = env.step(&left, obs.data());
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1.0);  // set_state starts afresh

  env.set_state(std::vector<double>{0.0, 0.0, threshold - 0.001, 1.0}, obs.data());
  EXPECT_TRUE(env.step(&left, obs.data()).terminated);
  env.set_state(std::vector<double>{0.0, 0.0, -threshold + 0.001, -1.0}, obs.data());
  EXPECT_TRUE(env.step(&right, obs.data()).terminated);
  env.set_state(std::vector<double>{0.0, 0.0, threshold - 0.01, 0.0}, obs.data());
  EXPECT_FALSE(env.step(&left, obs.data()).terminated);

  reset(env, 0);
  r = env.step(&right, obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.reward, 1.0);
}

TEST(CartPoleSwingUp, TerminatesOnlyOffTheTrackAndRewardsUpright) {
  auto env = make_env("CartPoleSwingUp-v1");
  std::vector<double> obs(5);
  const double right = 1.0;
  env->set_state(std::vector<double>{0.0, 0.0, 0.0, 0.0}, obs.data());
  StepResult r = env->step(&right, obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_NEAR(r.reward, 1.0, 1e-12);  // upright (theta is still 0 after one step)

  env->set_state(std::vector<double>{0.0, 0.0, std::numbers::pi, 0.0}, obs.data());
  r = env->step(&right, obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_NEAR(r.reward, 0.0, 1e-12);  // hanging down

  // A pole past any CartPole angle limit, spinning: not a termination.
  env->set_state(std::vector<double>{0.0, 0.0, 1.0, 20.0}, obs.data());
  r = env->step(&right, obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_NEAR(r.reward, (1.0 + std::cos(1.0 + 0.02 * 20.0)) / 2.0, 1e-12);
  EXPECT_NEAR(obs[2] * obs[2] + obs[3] * obs[3], 1.0, 1e-12);

  env->set_state(std::vector<double>{2.39, 1.0, std::numbers::pi, 0.0}, obs.data());
  EXPECT_TRUE(env->step(&right, obs.data()).terminated);
}

TEST(Acrobot, TerminatesWhenTheTipIsHighAndWrapsAngles) {
  auto env = make_env("Acrobot-v1");
  std::vector<double> obs(6);
  const double no_torque = 1.0;
  // Straight up (both angles pi from hanging), nearly at rest: -cos(pi) - cos(2 pi) = 2 > 1.
  env->set_state(std::vector<double>{std::numbers::pi - 0.01, 0.0, 0.0, 0.0}, obs.data());
  StepResult r = env->step(&no_torque, obs.data());
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);

  env->set_state(std::vector<double>{0.0, 0.0, 0.0, 0.0}, obs.data());
  r = env->step(&no_torque, obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);
  for (double v : env->get_state()) EXPECT_NEAR(v, 0.0, 1e-12);  // hanging at rest stays there

  // Fast spinning: angles stay in [-pi, pi], velocities within their bounds.
  env->set_state(std::vector<double>{3.0, -3.0, 12.0, -28.0}, obs.data());
  for (int i = 0; i < 20; ++i) {
    env->step(&no_torque, obs.data());
    const std::vector<double> s = env->get_state();
    EXPECT_LE(std::abs(s[0]), std::numbers::pi);
    EXPECT_LE(std::abs(s[1]), std::numbers::pi);
    EXPECT_LE(std::abs(s[2]), 4 * std::numbers::pi);
    EXPECT_LE(std::abs(s[3]), 9 * std::numbers::pi);
  }
}

TEST(MountainCar, TerminatesAtTheGoalAndStopsAtTheLeftWall) {
  auto env = make_env("MountainCar-v0");
  std::vector<double> obs(2);
  const double push_right = 2.0, push_left = 0.0;
  env->set_state(std::vector<double>{0.49, 0.05}, obs.data());
  StepResult r = env->step(&push_right, obs.data());
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);

  env->set_state(std::vector<double>{-1.19, -0.05}, obs.data());
  r = env->step(&push_left, obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(env->get_state(), (std::vector<double>{-1.2, 0.0}));

  // velocity = 0 + (2 - 1) 0.001 - 0.0025 cos(-1.5), position = -0.5 + velocity.
  env->set_state(std::vector<double>{-0.5, 0.0}, obs.data());
  env->step(&push_right, obs.data());
  const double v = 0.001 + std::cos(-1.5) * -0.0025;
  EXPECT_NEAR(obs[1], v, 1e-15);
  EXPECT_NEAR(obs[0], -0.5 + v, 1e-15);
}

TEST(MountainCarContinuous, RewardsTheGoalAndChargesForForce) {
  auto env = make_env("MountainCarContinuous-v0");
  std::vector<double> obs(2);
  const double full = 1.0, half = 0.5, more = 2.0, too_much = 3.0;
  env->set_state(std::vector<double>{0.44, 0.05}, obs.data());
  StepResult r = env->step(&full, obs.data());
  EXPECT_TRUE(r.terminated);
  EXPECT_DOUBLE_EQ(r.reward, 100.0 - 0.1);

  env->set_state(std::vector<double>{-0.5, 0.0}, obs.data());
  r = env->step(&half, obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_DOUBLE_EQ(r.reward, -0.1 * 0.25);
  // Gymnasium keeps this env's state in float32.
  for (double s : env->get_state()) EXPECT_EQ(static_cast<double>(static_cast<float>(s)), s);

  // Any force beyond 1 acts as 1; the cost is of the action as given.
  auto clipped = env->clone();
  r = env->step(&too_much, obs.data());
  EXPECT_DOUBLE_EQ(r.reward, -0.1 * 9.0);
  std::vector<double> clipped_obs(2);
  clipped->step(&more, clipped_obs.data());
  EXPECT_EQ(clipped->get_state(), env->get_state());
}

// Gymnasium's first step after reset runs in float64 and then stores float32;
// later steps run partly in float32. Either way the stored state is float32
// values (a compiler that drops those roundings fails here).
TEST(MountainCarContinuous, StoresItsStateInFloat32) {
  auto env = make_env("MountainCarContinuous-v0");
  std::vector<double> obs(2);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    reset(*env, seed);
    EXPECT_NE(static_cast<double>(static_cast<float>(env->get_state()[0])), env->get_state()[0]);
    for (int i = 0; i < 30; ++i) {
      const double action = 0.3 * ((i + static_cast<int>(seed)) % 5) - 0.6;
      env->step(&action, obs.data());
      for (double s : env->get_state()) EXPECT_EQ(static_cast<double>(static_cast<float>(s)), s) << seed << " " << i;
      EXPECT_EQ(obs, env->get_state());
    }
  }
}

TEST(Pendulum, NeverTerminatesAndCostsTheStateBeforeTheStep) {
  auto env = make_env("Pendulum-v1");
  std::vector<double> obs(3);
  const double torque = 1.0;
  // Upright at rest: the cost is only 0.001 u^2 (float32 in Gymnasium), thdot = 3 u dt.
  env->set_state(std::vector<double>{0.0, 0.0}, obs.data());
  StepResult r = env->step(&torque, obs.data());
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.reward, -static_cast<double>(0.001f));
  EXPECT_NEAR(obs[2], 0.15, 1e-15);
  EXPECT_NEAR(env->get_state()[0], 0.15 * 0.05, 1e-15);

  // The angle in the cost is normalised: 2 pi + 0.5 costs like 0.5; speed is clipped to 8.
  const double none = 0.0;
  env->set_state(std::vector<double>{2 * std::numbers::pi + 0.5, 10.0}, obs.data());
  r = env->step(&none, obs.data());
  EXPECT_NEAR(r.reward, -(0.25 + 0.1 * 100.0), 1e-12);
  EXPECT_EQ(obs[2], 8.0);
  for (int i = 0; i < 300; ++i) EXPECT_FALSE(env->step(&none, obs.data()).terminated);
}

}  // namespace
}  // namespace treevo
