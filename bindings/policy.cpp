#include "treevo/policy.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>

#include "actor.hpp"
#include "observation.hpp"
#include "value_caster.hpp"

namespace treevo::bindings {

namespace py = pybind11;
using namespace pybind11::literals;

void init_policy(py::module_& m) {
  py::class_<Policy, std::shared_ptr<Policy>> cls(m, "Policy", R"doc(
A tree together with the action space it acts in (the content of a policy
file). The tree is shared, not copied: setting its weights changes the policy.
)doc");
  cls.def(py::init<std::shared_ptr<Tree>, ActionSpace, std::optional<std::string>>(), "tree"_a, "action_space"_a,
          "env_id"_a = py::none());
  cls.def_property_readonly("tree", &Policy::shared_tree);
  cls.def_property_readonly("action_space", &Policy::action_space);
  cls.def_property_readonly("env_id", &Policy::env_id);
  cls.def_property_readonly("observation_dim", [](const Policy& p) { return p.tree().inputs(); });
  def_observation_method(cls, "act", [](Policy& p, const auto& obs) { return act_on(p, obs); },
                         "The action for one observation: an int (discrete) or a float64 array (box).");
  cls.def(
      "actor",
      [](const std::shared_ptr<Policy>& self) {
        return py::cpp_function([actor = std::make_shared<Actor>(self)](const py::object& obs) { return (*actor)(obs); },
                                py::name("act"), py::arg("obs"),
                                py::doc("Policy.act, reusing its box action array (see Policy.actor)."));
      },
      R"doc(
``act`` for an episode loop: a function obs -> action that gives the same
actions, but writes a box action into one float64 array that it returns again
at the next call unless something still holds it, so a step allocates nothing.
Keeping an action (or an env keeping it) is safe: the next call then fills a
fresh array.
)doc");
  cls.def("to_dict", &Policy::to_spec, "The whole policy file as plain data.");
  cls.def_static(
      "from_dict", [](const Value& spec) { return std::make_shared<Policy>(Policy::from_spec(spec)); }, "spec"_a,
      "Validates and builds a policy; ValueError names the offending field.");
}

}  // namespace treevo::bindings
