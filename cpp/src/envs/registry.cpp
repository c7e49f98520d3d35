// make_env and native_env_ids: the native environments by Gymnasium id.
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "treevo/env.hpp"
#include "treevo/envs/acrobot.hpp"
#include "treevo/envs/bipedal_walker.hpp"
#include "treevo/envs/cartpole.hpp"
#include "treevo/envs/cartpole_swingup.hpp"
#include "treevo/envs/mountain_car.hpp"
#include "treevo/envs/mountain_car_continuous.hpp"
#include "treevo/envs/mujoco.hpp"
#include "treevo/envs/pendulum.hpp"

namespace treevo {

namespace {

struct Entry {
  std::string_view id;
  std::unique_ptr<Env> (*make)();
};

template <class E>
std::unique_ptr<Env> make() {
  return std::make_unique<E>();
}

constexpr std::array kEntries = {
    Entry{CartPole::kTraits.id, &make<CartPole>},
    Entry{Acrobot::kTraits.id, &make<Acrobot>},
    Entry{MountainCar::kTraits.id, &make<MountainCar>},
    Entry{MountainCarContinuous::kTraits.id, &make<MountainCarContinuous>},
    Entry{Pendulum::kTraits.id, &make<Pendulum>},
    Entry{CartPoleSwingUp::kTraits.id, &make<CartPoleSwingUp>},
#ifdef TREEVO_NATIVE_WALKER
    Entry{BipedalWalker::kId, &make<BipedalWalker>},
    Entry{BipedalWalker::kHardcoreId,
          [] { return std::unique_ptr<Env>(std::make_unique<BipedalWalker>(WalkerTerrain::hardcore)); }},
    Entry{BipedalWalker::kHalfHardcoreId,
          [] { return std::unique_ptr<Env>(std::make_unique<BipedalWalker>(WalkerTerrain::half_hardcore)); }},
#endif
};

// The Gymnasium namespace the Python package registers these under.
constexpr std::string_view kNamespace = "treevo/";

}  // namespace

std::string_view without_namespace(std::string_view id) {
  if (id.starts_with(kNamespace)) id.remove_prefix(kNamespace.size());
  return id;
}

std::unique_ptr<Env> make_env(std::string_view id) {
  const std::string_view name = without_namespace(id);
  for (const Entry& entry : kEntries)
    if (entry.id == name) return entry.make();
  const auto& mujoco = mujoco_env_ids();
  if (std::find(mujoco.begin(), mujoco.end(), name) != mujoco.end()) return make_mujoco_env(name);
  std::string known;
  for (const std::string& known_id : native_env_ids()) known += (known.empty() ? "" : ", ") + known_id;
  throw std::invalid_argument("no native environment \"" + std::string(id) + "\": expected one of " + known +
                              " (optionally prefixed by \"treevo/\")");
}

#ifndef TREEVO_NATIVE_WALKER
// Built without Box2D there is no walker (bipedal_walker.cpp is left out), so no course either.
WalkerCourse bipedal_walker_course(std::uint64_t, WalkerTerrain) {
  throw std::invalid_argument("no native BipedalWalker-v3: treevo was built with TREEVO_NATIVE_WALKER=OFF");
}
WalkerCourse bipedal_walker_course(std::uint64_t, std::string_view env_id) {
  throw std::invalid_argument("no walker course for \"" + std::string(env_id) +
                              "\": treevo was built with TREEVO_NATIVE_WALKER=OFF");
}
#endif

std::vector<std::string> native_env_ids() {
  std::vector<std::string> ids;
  for (const Entry& entry : kEntries) ids.emplace_back(entry.id);
  // The MuJoCo envs only once libmujoco is loaded (treevo/envs/mujoco.hpp).
  if (mujoco_loaded())
    for (std::string_view id : mujoco_env_ids()) ids.emplace_back(id);
  return ids;
}

}  // namespace treevo
