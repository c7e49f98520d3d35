#include <pybind11/pybind11.h>

#include <string_view>

#include "treevo/json_text.hpp"
#include "treevo/limits.hpp"

namespace treevo::bindings {
void init_tree(pybind11::module_& m);
void init_action_space(pybind11::module_& m);
void init_policy(pybind11::module_& m);
void init_envs(pybind11::module_& m);
void init_episode(pybind11::module_& m);
void init_rollout(pybind11::module_& m);
}  // namespace treevo::bindings

PYBIND11_MODULE(_core, m) {
  m.doc() = "treevo's C++ core: binary-tree policies, growth and action decoding.";
  // ActionSpace first: Tree.rules takes one, and a signature names only types already bound.
  treevo::bindings::init_action_space(m);
  treevo::bindings::init_tree(m);
  treevo::bindings::init_policy(m);
  treevo::bindings::init_envs(m);
  treevo::bindings::init_episode(m);
  treevo::bindings::init_rollout(m);

  // treevo/limits.hpp, for the Python readers and for documentation.
  m.attr("MAX_INPUTS") = treevo::kMaxInputs;
  m.attr("MAX_OUTPUTS") = treevo::kMaxOutputs;
  m.attr("MAX_FUNCTION_WEIGHTS") = treevo::kMaxFunctionWeights;
  m.attr("MAX_TREE_WEIGHTS") = treevo::kMaxTreeWeights;
  m.attr("MAX_TREE_DEPTH") = treevo::kMaxTreeDepth;
  m.attr("MAX_NESTING") = treevo::kMaxNesting;
  m.attr("MAX_POLICY_FILE_BYTES") = treevo::kMaxPolicyFileBytes;
  m.def(
      "check_json_text",
      [](const pybind11::bytes& data) {
        char* buffer = nullptr;
        Py_ssize_t size = 0;
        PyBytes_AsStringAndSize(data.ptr(), &buffer, &size);
        treevo::check_json_text(std::string_view(buffer, static_cast<std::size_t>(size)));
      },
      pybind11::arg("data"), R"doc(
The checks every policy reader makes on a file's bytes before parsing them: no
UTF-8 byte order mark, valid UTF-8, objects and arrays nested at most
MAX_NESTING deep. ValueError names the problem (and the top-level field).
)doc");
}
