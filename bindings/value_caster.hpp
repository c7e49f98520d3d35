#pragma once
// Python objects <-> treevo::Value: plain data conversion only. Every check of
// what the data means happens in the C++ readers (Tree::from_spec, ...).
#include <pybind11/pybind11.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "treevo/json_text.hpp"
#include "treevo/limits.hpp"
#include "treevo/spec_reader.hpp"
#include "treevo/value.hpp"

namespace treevo::bindings {

namespace py = pybind11;

// Recursion is bounded by kMaxNesting (checked on entering each dict or
// list, so a 100,000-deep or cyclic structure fails with the one-line error
// the JSON readers give); the path of the item being read is kept as
// segments and joined only for an error message.
class ValueReader {
 public:
  Value read(py::handle src) {
    if (src.is_none()) return Value();
    if (PyBool_Check(src.ptr())) return Value(src.cast<bool>());
    if (PyLong_Check(src.ptr())) return read_int(src);
    if (PyFloat_Check(src.ptr())) return Value(PyFloat_AS_DOUBLE(src.ptr()));
    if (PyUnicode_Check(src.ptr())) return Value(src.cast<std::string>());
    if (PyDict_Check(src.ptr())) {
      const Level level(*this);
      Value::Object out;
      for (auto [key, item] : src.cast<py::dict>()) {
        if (!PyUnicode_Check(key.ptr()))
          throw SpecError(path(), "object keys must be strings, got " + excerpt(std::string(py::str(py::repr(key)))));
        auto name = key.cast<std::string>();
        path_.push_back({name, 0, false});
        Value value = read(item);
        path_.pop_back();
        out.emplace_back(std::move(name), std::move(value));
      }
      return Value(std::move(out));
    }
    // numpy scalars: integers expose __index__, floats __float__.
    const bool sequence = py::isinstance<py::sequence>(src);
    if (!sequence && py::hasattr(src, "__index__"))
      return read(py::reinterpret_borrow<py::object>(src).attr("__index__")());
    if (!sequence && py::hasattr(src, "__float__"))
      return Value(py::reinterpret_borrow<py::object>(src).attr("__float__")().cast<double>());
    if (sequence) {
      const Level level(*this);
      Value::Array out;
      std::size_t i = 0;
      for (py::handle item : py::iter(src)) {
        path_.push_back({{}, i++, true});
        out.push_back(read(item));
        path_.pop_back();
      }
      return Value(std::move(out));
    }
    throw SpecError(path(), "expected plain data (dict, list, str, number, bool, None), got " +
                                std::string(py::str(py::type::handle_of(src).attr("__name__"))));
  }

 private:
  struct Segment {
    std::string key;
    std::size_t index;
    bool is_index;
  };

  struct Level {
    explicit Level(ValueReader& r) : reader(r) {
      // Named by the top-level field, as check_json_text names it.
      if (++reader.depth_ > kMaxNesting)
        throw SpecError(reader.path(1), std::string(nesting_problem()));
    }
    ~Level() { --reader.depth_; }
    ValueReader& reader;
  };

  // Beyond int64 an integer is a double, as nlohmann's reader makes it;
  // beyond a double's range it is infinite, which the readers reject by name.
  static Value read_int(py::handle src) {
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(src.ptr(), &overflow);
    if (overflow == 0) return Value(static_cast<std::int64_t>(i));
    const double d = PyLong_AsDouble(src.ptr());
    if (d == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      return Value(overflow < 0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity());
    }
    return Value(d);
  }

  std::string path(std::size_t segments = std::string::npos) const {
    std::string out;
    for (std::size_t k = 0; k < path_.size() && k < segments; ++k)
      out = path_[k].is_index ? join_path(out, path_[k].index) : join_path(out, excerpt(path_[k].key));
    return out;
  }

  std::vector<Segment> path_;
  int depth_ = 0;
};

inline Value to_value(py::handle src) { return ValueReader().read(src); }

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
    value = treevo::bindings::to_value(src);
    return true;
  }

  static handle cast(const treevo::Value& v, return_value_policy, handle) {
    return treevo::bindings::from_value(v).release();
  }
};

}  // namespace pybind11::detail
