#include "treevo/action_space.hpp"

#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "value_caster.hpp"

namespace treevo::bindings {

namespace py = pybind11;
using namespace pybind11::literals;

void init_action_space(py::module_& m) {
  py::class_<ActionSpace> cls(m, "ActionSpace", R"doc(
How a leaf output becomes an action: the index of the largest output for a
discrete space, each output clipped to [0, 1] and rescaled to [low, high] for
a box. Build one with ActionSpace.discrete(n) or ActionSpace.box(low, high).
)doc");
  cls.def_static("discrete", &ActionSpace::discrete, "n"_a, "start"_a = 0);
  cls.def_static("box", &ActionSpace::box, "low"_a, "high"_a);
  cls.def_property_readonly("type", [](const ActionSpace& s) { return s.is_discrete() ? "discrete" : "box"; });
  cls.def_property_readonly("n", &ActionSpace::n);
  cls.def_property_readonly("start", &ActionSpace::start);
  cls.def_property_readonly("low", &ActionSpace::low);
  cls.def_property_readonly("high", &ActionSpace::high);
  cls.def_property_readonly("tree_outputs", &ActionSpace::tree_outputs, "Leaf outputs this space needs.");
  cls.def(
      "decode",
      [](const ActionSpace& s, const py::array_t<double, py::array::c_style | py::array::forcecast>& output)
          -> py::object {
        if (output.ndim() != 1 || output.shape(0) != s.tree_outputs())
          throw std::invalid_argument("the output has shape " + std::string(py::str(output.attr("shape"))) +
                                      ", this action space decodes (" + std::to_string(s.tree_outputs()) + ",)");
        Eigen::Map<const Eigen::VectorXd> y(output.data(), s.tree_outputs());
        if (s.is_discrete()) return py::int_(s.decode_discrete(y));
        py::array_t<double> action(s.tree_outputs());
        s.decode_box(y, action.mutable_data());
        return action;
      },
      "output"_a, "The action for one leaf output.");
  cls.def("to_dict", &ActionSpace::to_spec);
  cls.def_static(
      "from_dict", [](const Value& spec) { return ActionSpace::from_spec(spec); }, "spec"_a);
  cls.def(py::self == py::self);
  cls.def("__repr__", [](const ActionSpace& s) {
    if (s.is_discrete()) return "ActionSpace.discrete(" + std::to_string(s.n()) + ")";
    return "ActionSpace.box(<" + std::to_string(s.low().size()) + " bounds>)";
  });
}

}  // namespace treevo::bindings
