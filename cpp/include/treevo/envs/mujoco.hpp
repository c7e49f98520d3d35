#pragma once
// Gymnasium 1.x's MuJoCo locomotion envs, version 5 (gymnasium/envs/mujoco/
// swimmer_v5.py, hopper_v5.py, half_cheetah_v5.py, walker2d_v5.py, ant_v5.py
// with their default arguments), stepped by libmujoco from C++: Gymnasium's
// model XML (cpp/src/envs/mujoco/), frame skip, observation, reward,
// termination and reset distributions. From the same state and actions an
// episode is Gymnasium's to the last bit (tests/python/test_mujoco_envs.py).
//
// libmujoco is not linked: it is opened at run time (dlopen) from the path
// load_mujoco is given (treevo.native_envs passes the installed `mujoco`
// wheel's, `pip install treevo[mujoco]`) or from $TREEVO_MUJOCO_LIB. treevo
// compiles against MuJoCo's headers of one release (cpp/third_party/mujoco),
// whose struct layouts must be the library's, so only that release loads.
// Until one is loaded, native_env_ids() leaves these envs out and make_env
// says how to get them.
//
// Actions: Box(ctrlrange) of the model's actuators (all [-1, 1]), written to
// mjData.ctrl as given (MuJoCo clamps them; the control cost uses them
// unclamped, as Gymnasium's). State: (qpos, qvel); set_state starts from it
// as a reset does (mj_resetData, then mj_forward), so a native env set to the
// state of Gymnasium's env just after its reset plays Gymnasium's episode.
// Mid-episode, clone() copies everything, the solver's warm start included;
// get_state/set_state drop that warm start, which moves the next steps by
// about the solver's tolerance. Reset draws Gymnasium's distributions from
// treevo::Rng: the same law, not NumPy's numbers.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "treevo/env.hpp"

namespace treevo {

// The MuJoCo release treevo is compiled against, e.g. "4.2.0".
std::string mujoco_required_version();

// Opens libmujoco at `path`. std::runtime_error naming the path when it cannot
// be opened, lacks a function, or is another release than
// mujoco_required_version(); again with the path already loaded: nothing.
void load_mujoco(const std::string& path);

// Whether libmujoco is loaded (on the first call, from $TREEVO_MUJOCO_LIB if set).
bool mujoco_loaded();

// The MuJoCo env ids, without the treevo/ namespace, loaded or not.
const std::vector<std::string_view>& mujoco_env_ids();

// The env `name` (an id of mujoco_env_ids()); std::invalid_argument saying
// how to install libmujoco when it is not loaded.
std::unique_ptr<Env> make_mujoco_env(std::string_view name);

}  // namespace treevo
