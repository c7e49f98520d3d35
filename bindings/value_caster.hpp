#pragma once
// Python objects <-> treevo::Value: plain data conversion only. Every check of
// what the data means happens in the C++ readers (Tree::from_spec, ...).
#include <pybind11/pybind11.h>

#include <string>

#include "treevo/spec_reader.hpp"
#include "treevo/value.hpp"

namespace treevo::bindings {

namespace py = pybind11;

inline Value to_value(py::handle src, const std::string& path) {
  if (src.is_none()) return Value();
  if (PyBool_Check(src.ptr())) return Value(src.cast<bool>());
  if (PyLong_Check(src.ptr())) {
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(src.ptr(), &overflow);
    if (overflow == 0) return Value(static_cast<std::int64_t>(i));
    return Value(PyLong_AsDouble(src.ptr()));
  }
  if (PyFloat_Check(src.ptr())) return Value(PyFloat_AS_DOUBLE(src.ptr()));
  if (PyUnicode_Check(src.ptr())) return Value(src.cast<std::string>());
  if (PyDict_Check(src.ptr())) {
    Value::Object out;
    for (auto [key, item] : src.cast<py::dict>()) {
      if (!PyUnicode_Check(key.ptr()))
        throw SpecError(path, "object keys must be strings, got " + std::string(py::str(py::repr(key))));
      const auto name = key.cast<std::string>();
      out.emplace_back(name, to_value(item, join_path(path, name)));
    }
    return Value(std::move(out));
  }
  // numpy scalars: integers expose __index__, floats __float__.
  const bool sequence = py::isinstance<py::sequence>(src);
  if (!sequence && py::hasattr(src, "__index__"))
    return to_value(py::reinterpret_borrow<py::object>(src).attr("__index__")(), path);
  if (!sequence && py::hasattr(src, "__float__"))
    return Value(py::reinterpret_borrow<py::object>(src).attr("__float__")().cast<double>());
  if (py::isinstance<py::sequence>(src)) {
    Value::Array out;
    std::size_t i = 0;
    for (py::handle item : py::iter(src)) out.push_back(to_value(item, join_path(path, i++)));
    return Value(std::move(out));
  }
  throw SpecError(path, "expected plain data (dict, list, str, number, bool, None), got " +
                            std::string(py::str(py::type::handle_of(src).attr("__name__"))));
}

inline py::object from_value(const Value& v) {
  if (v.is_null()) return py::none();
  if (v.is_bool()) return py::bool_(v.as_bool());
  if (v.is_int()) return py::int_(v.as_int());
  if (v.is_double()) return py::float_(v.as_number());
  if (v.is_string()) return py::str(v.as_string());
  if (v.is_array()) {
    py::list out;
    for (const Value& item : v.as_array()) out.append(from_value(item));
    return out;
  }
  py::dict out;
  for (const auto& [name, item] : v.as_object()) out[py::str(name)] = from_value(item);
  return out;
}

}  // namespace treevo::bindings

namespace pybind11::detail {

template <>
struct type_caster<treevo::Value> {
  PYBIND11_TYPE_CASTER(treevo::Value, const_name("dict[str, typing.Any]"));

  bool load(handle src, bool /*convert*/) {
    value = treevo::bindings::to_value(src, "");
    return true;
  }

  static handle cast(const treevo::Value& v, return_value_policy, handle) {
    return treevo::bindings::from_value(v).release();
  }
};

}  // namespace pybind11::detail
