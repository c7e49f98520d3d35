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

// A numpy array already checked to hold C-contiguous T: what the observation
// methods read, in place. Checked by hand rather than through array_t's caster,
// which builds a new array reference per call (numpy's PyArray_FromAny), the
// larger part of a Python act call, on every step of a Python episode
// (benchmarks/README.md, activation.py, has the measurements).
template <class T>
class ObservationArray {
 public:
  explicit ObservationArray(const py::array& array) : array_(array) {}
  const T* data() const { return static_cast<const T*>(array_.data()); }
  py::ssize_t ndim() const { return array_.ndim(); }
  py::ssize_t shape(py::ssize_t axis) const { return array_.shape(axis); }
  py::object attr(const char* name) const { return array_.attr(name); }

 private:
  const py::array& array_;
};

template <class T>
bool holds(const py::array& obs) {
  return py::isinstance<py::array_t<T, py::array::c_style>>(obs);
}

// Calls fn(ObservationArray<float or double>) on a numpy array: float32 or
// float64 C-contiguous read in place, anything else converted once to float64.
template <class Fn>
decltype(auto) with_observation(const py::array& obs, Fn&& fn) {
  if (holds<float>(obs)) return fn(ObservationArray<float>(obs));
  if (holds<double>(obs)) return fn(ObservationArray<double>(obs));
  const py::array converted = Float64Array::ensure(obs);  // null (error cleared) if numpy cannot
  if (!converted)
    throw std::invalid_argument("the observation has dtype " + std::string(py::str(obs.dtype())) +
                                ", which does not convert to float64");
  return fn(ObservationArray<double>(converted));
}

// Registers `name` twice: numpy arrays (with_observation), then anything else
// numpy can convert (lists, scalars) as float64.
template <class Class, class Fn>
void def_observation_method(Class& cls, const char* name, Fn&& fn, const char* doc) {
  using Self = typename Class::type;
  cls.def(
      name,
      [fn](Self& self, const py::array& obs) {
        return with_observation(obs, [&](const auto& array) { return fn(self, array); });
      },
      py::arg("obs"), doc);
  cls.def(name, [fn](Self& self, const Float64Array& obs) { return fn(self, ObservationArray<double>(obs)); },
          py::arg("obs"), doc);
}

}  // namespace treevo::bindings
