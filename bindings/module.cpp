#include <pybind11/pybind11.h>

namespace treevo::bindings {
void init_tree(pybind11::module_& m);
void init_action_space(pybind11::module_& m);
void init_policy(pybind11::module_& m);
void init_envs(pybind11::module_& m);
void init_episode(pybind11::module_& m);
void init_rollout(pybind11::module_& m);
void init_work_counter(pybind11::module_& m);
}  // namespace treevo::bindings

PYBIND11_MODULE(_core, m) {
  m.doc() = "treevo's C++ core: binary-tree policies, growth and action decoding.";
  treevo::bindings::init_tree(m);
  treevo::bindings::init_action_space(m);
  treevo::bindings::init_policy(m);
  treevo::bindings::init_envs(m);
  treevo::bindings::init_episode(m);
  treevo::bindings::init_rollout(m);
  treevo::bindings::init_work_counter(m);
}
