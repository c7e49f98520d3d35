#include "treevo/spec_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "treevo/json_text.hpp"

namespace treevo {

namespace {

std::string describe(const Value& v) {
  std::ostringstream out;
  out << v.type_name();
  if (v.is_string()) out << " \"" << excerpt(v.as_string()) << '"';
  else if (v.is_number()) out << " (" << v.as_number() << ')';
  else if (v.is_bool()) out << " (" << (v.as_bool() ? "true" : "false") << ')';
  return out.str();
}

}  // namespace

SpecError::SpecError(const std::string& path, const std::string& problem)
    : std::invalid_argument(path.empty() ? problem : path + ": " + problem) {}

std::string join_path(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return std::string(parent) + "." + std::string(key);
}

std::string join_path(std::string_view parent, std::size_t index) {
  return std::string(parent) + "[" + std::to_string(index) + "]";
}

ObjectReader::ObjectReader(const Value& value, std::string path) : path_(std::move(path)) {
  if (!value.is_object()) throw SpecError(path_, "expected an object, got " + describe(value));
  object_ = &value.as_object();
}

bool ObjectReader::has(std::string_view key) const {
  return std::any_of(object_->begin(), object_->end(), [&](const auto& kv) { return kv.first == key; });
}

const Value* ObjectReader::optional(std::string_view key) {
  seen_.emplace_back(key);
  for (const auto& [name, value] : *object_)
    if (name == key) return value.is_null() ? nullptr : &value;
  return nullptr;
}

const Value& ObjectReader::required(std::string_view key) {
  const Value* v = optional(key);
  if (!v) throw SpecError(join_path(path_, key), "required field is missing");
  return *v;
}

std::string ObjectReader::string(std::string_view key) {
  const Value& v = required(key);
  if (!v.is_string()) throw SpecError(join_path(path_, key), "expected a string, got " + describe(v));
  return v.as_string();
}

std::string ObjectReader::string_choice(std::string_view key, std::initializer_list<std::string_view> choices) {
  std::string s = string(key);
  if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  std::string expected;
  for (auto c : choices) expected += (expected.empty() ? "\"" : ", \"") + std::string(c) + "\"";
  throw SpecError(join_path(path_, key), "expected one of " + expected + ", got \"" + excerpt(s) + "\"");
}

namespace {

std::int64_t checked_integer(const Value& v, const std::string& path, std::int64_t min, std::int64_t max) {
  std::int64_t i = 0;
  if (v.is_int()) {
    i = v.as_int();
  } else if (v.is_double() && std::isfinite(v.as_number()) && v.as_number() == std::floor(v.as_number()) &&
             std::abs(v.as_number()) < 9.0e15) {
    i = static_cast<std::int64_t>(v.as_number());
  } else {
    throw SpecError(path, "expected an integer, got " + describe(v));
  }
  if (i < min || i > max)
    throw SpecError(path, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                              "], got " + std::to_string(i));
  return i;
}

}  // namespace

std::int64_t ObjectReader::integer(std::string_view key, std::int64_t min, std::int64_t max) {
  return checked_integer(required(key), join_path(path_, key), min, max);
}

std::int64_t ObjectReader::integer_or(std::string_view key, std::int64_t fallback, std::int64_t min,
                                      std::int64_t max) {
  const Value* v = optional(key);
  return v ? checked_integer(*v, join_path(path_, key), min, max) : fallback;
}

bool ObjectReader::boolean_or(std::string_view key, bool fallback) {
  const Value* v = optional(key);
  if (!v) return fallback;
  if (!v->is_bool()) throw SpecError(join_path(path_, key), "expected true or false, got " + describe(*v));
  return v->as_bool();
}

std::vector<double> ObjectReader::numbers(std::string_view key, long expected_size) {
  const std::string path = join_path(path_, key);
  const Value& v = required(key);
  if (!v.is_array()) throw SpecError(path, "expected an array of numbers, got " + describe(v));
  const auto& items = v.as_array();
  if (expected_size >= 0 && static_cast<long>(items.size()) != expected_size)
    throw SpecError(path, "expected " + std::to_string(expected_size) + " numbers, got " +
                              std::to_string(items.size()));
  std::vector<double> out;
  out.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!items[i].is_number()) throw SpecError(join_path(path, i), "expected a number, got " + describe(items[i]));
    double x = items[i].as_number();
    if (!std::isfinite(x)) throw SpecError(join_path(path, i), "expected a finite number, got " + describe(items[i]));
    out.push_back(x);
  }
  return out;
}

void ObjectReader::reject_unknown() const {
  for (const auto& [name, value] : *object_)
    if (std::find(seen_.begin(), seen_.end(), name) == seen_.end())
      throw SpecError(join_path(path_, excerpt(name)), "unknown field");
}

}  // namespace treevo
