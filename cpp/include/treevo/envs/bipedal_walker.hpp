#pragma once
// BipedalWalker-v3 on Box2D in C++: Gymnasium 1.x's walker (gymnasium/envs/
// box2d/bipedal_walker.py) with the same bodies, joints, motors, lidar, terrain
// generator, reward and termination, run without Python: 3.9x the steps per
// second of Gymnasium's (benchmarks/native_envs.py). The hardcore course is
// BipedalWalkerHardcore-v3: stumps, stairs and pits (Gymnasium's hardcore
// generator and its sizes) and a time limit of 2000. treevo's own
// BipedalWalkerHardcoreHalf-v3 follows a stretch of grass by an obstacle with
// probability 1/2, else by more grass (about two thirds of the obstacles a course): a curriculum's
// middle step between the two courses, for training only.
//
// Unlike the classic-control envs this is a port, not a bit-exact mirror. It
// runs on Box2D 2.3.2, the engine Gymnasium's pybox2d bundles (built from
// pybox2d's source, cmake/Dependencies.cmake), so the physics is Gymnasium's;
// but it draws the terrain and the start push from treevo::Rng, not NumPy's
// generator, so a seed plays another course than Gymnasium's, and float32
// roundings in Gymnasium's Python reward are not mirrored. A policy scores
// alike on both over many episodes (tests/python/test_bipedal_walker.py); a
// result is still claimed on Gymnasium's env (`treevo eval --env BipedalWalker-v3`).
//
// Action: Box(-1, 1, (4,)), hip and knee motors of both legs: sign = the
//   direction, |a| (clipped to 1) = the share of the 80 N·m torque.
// Observation (24): hull angle, angular speed, horizontal and vertical speed,
//   per leg hip angle and speed, knee angle and speed, ground contact, then
//   10 lidar fractions.
// Reward: 130 per course unit of forward progress of the hull, minus 5 per
//   radian of hull tilt change, minus 0.028 per unit of |a| per motor; -100
//   and the end when the hull touches the ground or leaves the course on the
//   left; the end at the course's far end. Time limit 1600 (hardcore 2000), threshold 300.
// State: a Box2D world, which no vector describes: get_state and set_state
//   throw, and clone() is a fresh walker (reset before stepping).
#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "treevo/env.hpp"

namespace treevo {

// The course a seed lays (reset draws it first, so it is the seed's alone), in
// Gymnasium's units: for tests against Gymnasium's terrain and for telling
// which obstacle a walker fell at.
struct WalkerCourse {
  std::vector<double> ground_y;  // the ground's height at x = i * 14 / 30, i < 200
  // The hardcore obstacles, each an axis-aligned box (x_left, y_bottom, x_right, y_top), in the order
  // Gymnasium lays them: a stump is one box, a pit two walls, a staircase one box per step.
  std::vector<std::array<double, 4>> boxes;
};
// Which course a walker walks: Gymnasium's two, and the half-hardcore one between them.
enum class WalkerTerrain { normal, half_hardcore, hardcore };

// Throws std::invalid_argument when built without the walker (TREEVO_NATIVE_WALKER=OFF).
WalkerCourse bipedal_walker_course(std::uint64_t seed, WalkerTerrain terrain);
// The course make_env(env_id).reset(seed) lays, for a walker's id (optionally "treevo/"-prefixed).
// Throws std::invalid_argument naming the id for any other (and for every id without the walker).
WalkerCourse bipedal_walker_course(std::uint64_t seed, std::string_view env_id);

class BipedalWalker final : public Env {
 public:
  static constexpr std::string_view kId = "BipedalWalker-v3";
  static constexpr std::string_view kHardcoreId = "BipedalWalkerHardcore-v3";
  static constexpr std::string_view kHalfHardcoreId = "BipedalWalkerHardcoreHalf-v3";

  explicit BipedalWalker(WalkerTerrain terrain = WalkerTerrain::normal);
  ~BipedalWalker() override;
  BipedalWalker(const BipedalWalker&) = delete;
  BipedalWalker& operator=(const BipedalWalker&) = delete;

  std::string_view id() const override;
  int observation_dim() const override { return 24; }
  ActionSpace action_space() const override;
  int max_episode_steps() const override { return terrain_ == WalkerTerrain::normal ? 1600 : 2000; }
  std::optional<double> reward_threshold() const override { return 300.0; }

  void reset(std::uint64_t seed, double* obs) override;
  StepResult step(const double* action, double* obs) override;

  std::vector<double> get_state() const override;
  void set_state(std::span<const double> state, double* obs) override;
  std::unique_ptr<Env> clone() const override;

 private:
  struct World;  // the Box2D world and its bodies, kept out of this header
  WalkerTerrain terrain_;
  std::unique_ptr<World> world_;
};

}  // namespace treevo
