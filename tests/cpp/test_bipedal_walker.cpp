// The Box2D walker port (built unless TREEVO_NATIVE_WALKER=OFF; skipped otherwise).
// Reference numbers are Gymnasium 1.x's BipedalWalker-v3 (pybox2d 2.3).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "treevo/env.hpp"
#include "treevo/envs/bipedal_walker.hpp"

namespace treevo {
namespace {

class Walker : public testing::Test {
 protected:
  void SetUp() override {
    const std::vector<std::string> ids = native_env_ids();
    if (std::find(ids.begin(), ids.end(), "BipedalWalker-v3") == ids.end())
      GTEST_SKIP() << "built without Box2D: no native BipedalWalker-v3";
    env = make_env("BipedalWalker-v3");
  }
  std::unique_ptr<Env> env;
  std::array<double, 24> obs{};
};

TEST_F(Walker, RegistersGymnasiumsSpacesAndLimits) {
  EXPECT_EQ(env->observation_dim(), 24);
  EXPECT_EQ(env->action_space(), ActionSpace::box({-1, -1, -1, -1}, {1, 1, 1, 1}));
  EXPECT_EQ(env->max_episode_steps(), 1600);
  EXPECT_EQ(env->reward_threshold(), 300.0);
}

// The start pad is flat and the walker starts at one place, so the lidar's
// first readings are geometry alone: Gymnasium's to float32 precision.
TEST_F(Walker, FirstLidarReadingsAreGymnasiums) {
  const std::array<double, 8> gymnasium = {0.4408142, 0.4458203, 0.4614230, 0.4895504,
                                           0.5341030, 0.6024613, 0.7091492, 0.8859322};
  for (std::uint64_t seed : {0, 1, 7}) {
    env->reset(seed, obs.data());
    for (std::size_t i = 0; i < gymnasium.size(); ++i) EXPECT_NEAR(obs[14 + i], gymnasium[i], 1e-5) << seed;
    EXPECT_EQ(obs[8], 1.0);  // both lower legs stand on the ground
    EXPECT_EQ(obs[13], 1.0);
  }
}

// Motors off, the walker folds and its hull hits the ground: in Gymnasium after
// 114-121 steps with returns -91.85 to -92.07 (seeds 0-4).
TEST_F(Walker, FallsAsGymnasiumsDoesWithTheMotorsOff) {
  const std::array<double, 4> off{};
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    env->reset(seed, obs.data());
    double total = 0.0;
    StepResult step;
    int steps = 0;
    while (!step.terminated && steps < 1600) {
      step = env->step(off.data(), obs.data());
      total += step.reward;
      ++steps;
    }
    EXPECT_TRUE(step.terminated) << seed;
    EXPECT_EQ(step.reward, -100.0) << seed;
    EXPECT_GE(steps, 105) << seed;
    EXPECT_LE(steps, 130) << seed;
    EXPECT_NEAR(total, -91.95, 0.5) << seed;
  }
}

// A motor reads the sign of its action and |a| clipped to 1, as Gymnasium's does.
TEST_F(Walker, ClipsActionsBeyondTheBox) {
  const std::array<double, 4> wide = {2.0, -3.0, 0.5, 1.0};
  const std::array<double, 4> clipped = {1.0, -1.0, 0.5, 1.0};
  std::unique_ptr<Env> other = make_env("BipedalWalker-v3");
  std::array<double, 24> other_obs{};
  env->reset(3, obs.data());
  other->reset(3, other_obs.data());
  for (int i = 0; i < 40; ++i) {
    const StepResult a = env->step(wide.data(), obs.data());
    const StepResult b = other->step(clipped.data(), other_obs.data());
    ASSERT_EQ(a.reward, b.reward) << i;
    ASSERT_EQ(obs, other_obs) << i;
  }
}

TEST_F(Walker, HasNoStateVectorAndClonesAFreshWalker) {
  EXPECT_THROW(env->get_state(), std::invalid_argument);
  EXPECT_THROW(env->set_state(std::vector<double>(24), obs.data()), std::invalid_argument);
  const std::array<double, 4> action = {0.3, -0.2, 0.1, 0.4};
  EXPECT_THROW(env->step(action.data(), obs.data()), std::logic_error);  // no episode yet

  env->reset(5, obs.data());
  std::unique_ptr<Env> copy = env->clone();
  std::array<double, 24> copy_obs{};
  copy->reset(5, copy_obs.data());
  EXPECT_EQ(copy_obs, obs);
  for (int i = 0; i < 20; ++i) {
    env->step(action.data(), obs.data());
    copy->step(action.data(), copy_obs.data());
  }
  EXPECT_EQ(copy_obs, obs);
}

// The hardcore walker is the same walker on Gymnasium's obstacle course, with its 2000-step limit.
TEST_F(Walker, HardcoreIsTheSameWalkerOnAnObstacleCourse) {
  std::unique_ptr<Env> hardcore = make_env("treevo/BipedalWalkerHardcore-v3");
  EXPECT_EQ(hardcore->id(), "BipedalWalkerHardcore-v3");
  EXPECT_EQ(hardcore->clone()->id(), "BipedalWalkerHardcore-v3");
  EXPECT_EQ(hardcore->max_episode_steps(), 2000);
  EXPECT_EQ(hardcore->reward_threshold(), 300.0);
  EXPECT_EQ(hardcore->action_space(), env->action_space());
  // Both start on the flat pad: the same lidar (the start push differs: the course took other numbers).
  std::array<double, 24> hardcore_obs{};
  hardcore->reset(4, hardcore_obs.data());
  env->reset(4, obs.data());
  for (std::size_t i = 14; i < 22; ++i) EXPECT_EQ(hardcore_obs[i], obs[i]) << i;
}

// Gymnasium's obstacle shapes, in steps of 14/30: stumps 1x1 or 2x2, pit walls 1 wide and 4 deep,
// stairs 4 wide and 1 high; none before the start pad's 20 steps. Returns the course's boxes.
int expect_gymnasiums_obstacle_shapes(const WalkerCourse& course, std::uint64_t seed) {
  constexpr double step = 14.0 / 30.0;
  EXPECT_EQ(course.ground_y.size(), 200u) << seed;
  for (const auto& [x0, y0, x1, y1] : course.boxes) {
    const long w = std::lround((x1 - x0) / step);
    const long h = std::lround((y1 - y0) / step);
    EXPECT_TRUE((w == h && (w == 1 || w == 2)) || (w == 1 && h == 4) || (w == 4 && h == 1)) << w << "x" << h;
    EXPECT_GE(x0, 20 * step - 1e-9) << seed;
  }
  return static_cast<int>(course.boxes.size());
}

// The hardcore course holds them; the normal course none.
TEST_F(Walker, CoursesHoldGymnasiumsObstacleShapes) {
  int boxes = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    EXPECT_TRUE(bipedal_walker_course(seed, WalkerTerrain::normal).boxes.empty()) << seed;
    boxes += expect_gymnasiums_obstacle_shapes(bipedal_walker_course(seed, WalkerTerrain::hardcore), seed);
  }
  EXPECT_GT(boxes, 50 * 10);  // a dozen obstacles a course, most of one or two boxes
}

// The half-hardcore course: the same obstacle shapes after the start pad, fewer of them (a stretch of
// grass is followed by one with probability 1/2), and the hardcore time limit under its own id.
TEST_F(Walker, HalfHardcoreCoursesLayFewerOfTheSameObstacles) {
  int half = 0, hard = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    half += expect_gymnasiums_obstacle_shapes(bipedal_walker_course(seed, WalkerTerrain::half_hardcore), seed);
    hard += static_cast<int>(bipedal_walker_course(seed, WalkerTerrain::hardcore).boxes.size());
  }
  // 0.66 of the hardcore boxes over 2,000 seeds: grass can follow grass, an obstacle never follows one
  EXPECT_GT(half, 6 * hard / 10) << half << " boxes against " << hard;
  EXPECT_LT(half, 7 * hard / 10) << half << " boxes against " << hard;
  const std::unique_ptr<Env> walker = make_env("treevo/BipedalWalkerHardcoreHalf-v3");
  EXPECT_EQ(walker->id(), "BipedalWalkerHardcoreHalf-v3");
  EXPECT_EQ(walker->clone()->id(), "BipedalWalkerHardcoreHalf-v3");
  EXPECT_EQ(walker->max_episode_steps(), 2000);
}

// By id, the course is the one that id's env lays, prefixed or not (and each terrain's walker reports that
// id); any other id is refused by name.
TEST_F(Walker, CoursesByIdAreTheirEnvsCourses) {
  const std::array<std::pair<std::string, WalkerTerrain>, 3> ids = {{
      {"BipedalWalker-v3", WalkerTerrain::normal},
      {"treevo/BipedalWalkerHardcore-v3", WalkerTerrain::hardcore},
      {"BipedalWalkerHardcoreHalf-v3", WalkerTerrain::half_hardcore},
  }};
  for (const auto& [id, terrain] : ids) {
    const WalkerCourse by_id = bipedal_walker_course(7, id), by_terrain = bipedal_walker_course(7, terrain);
    EXPECT_EQ(by_id.ground_y, by_terrain.ground_y) << id;
    EXPECT_EQ(by_id.boxes, by_terrain.boxes) << id;
  }
  EXPECT_NE(bipedal_walker_course(7, "BipedalWalkerHardcoreHalf-v3").boxes,
            bipedal_walker_course(7, "BipedalWalkerHardcore-v3").boxes);
  try {
    bipedal_walker_course(7, "treevo/Pendulum-v1");
    FAIL() << "a course for Pendulum";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("no walker course for \"treevo/Pendulum-v1\""), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(bipedal_walker_course(7, "BipedalWalkerHardcore-v4"), std::invalid_argument);
  EXPECT_THROW(bipedal_walker_course(7, "treevo/Hopper-v5"), std::invalid_argument);  // refused by name, not built
  for (const auto& [id, terrain] : ids) EXPECT_EQ(BipedalWalker(terrain).id(), id.substr(id.find('/') + 1));
}

}  // namespace
}  // namespace treevo
