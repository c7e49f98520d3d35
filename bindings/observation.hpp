#pragma once
// Observations arrive as float32 or float64 numpy arrays and are read in
// place; anything else (lists, other dtypes) is converted once to float64.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

namespace treevo::bindings {

namespace py = pybind11;

using Float32Array = py::array_t<float, py::array::c_style>;
using Float64Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <class Array>
void check_observation(const Array& obs, int inputs) {
  if (obs.ndim() != 1 || obs.shape(0) != inputs)
    throw std::invalid_argument("the observation has shape " + std::string(py::str(py::tuple(obs.attr("shape")))) +
                                ", the tree takes (" + std::to_string(inputs) + ",)");
}

template <class Array>
py::ssize_t check_batch(const Array& obs, int inputs) {
  if (obs.ndim() != 2 || obs.shape(1) != inputs)
    throw std::invalid_argument("the observations have shape " + std::string(py::str(py::tuple(obs.attr("shape")))) +
                                ", activate_batch takes (n, " + std::to_string(inputs) + ")");
  return obs.shape(0);
}

// Registers `name` twice: float32 read in place (no conversion allowed), then
// float64 (converting anything else).
template <class Class, class Fn>
void def_observation_method(Class& cls, const char* name, Fn&& fn, const char* doc) {
  cls.def(name, [fn](typename Class::type& self, const Float32Array& obs) { return fn(self, obs); },
          py::arg("obs").noconvert(), doc);
  cls.def(name, [fn](typename Class::type& self, const Float64Array& obs) { return fn(self, obs); },
          py::arg("obs"), doc);
}

}  // namespace treevo::bindings
