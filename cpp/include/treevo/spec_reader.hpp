#pragma once
// Reading a Value with errors that name the offending field by its path
// ("tree.left.weights: expected 9 numbers, got 8").
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "treevo/value.hpp"

namespace treevo {

// Raised for any malformed spec; a std::invalid_argument, so Python sees ValueError.
class SpecError : public std::invalid_argument {
 public:
  SpecError(const std::string& path, const std::string& problem);
};

std::string join_path(std::string_view parent, std::string_view key);
std::string join_path(std::string_view parent, std::size_t index);

// A view of one object in the spec that knows its own path and rejects
// fields it was not asked about.
class ObjectReader {
 public:
  ObjectReader(const Value& value, std::string path);

  const std::string& path() const { return path_; }
  bool has(std::string_view key) const;

  const Value& required(std::string_view key);
  const Value* optional(std::string_view key);  // absent or null -> nullptr

  std::string string(std::string_view key);
  std::string string_choice(std::string_view key, std::initializer_list<std::string_view> choices);
  std::int64_t integer(std::string_view key, std::int64_t min, std::int64_t max);
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t min, std::int64_t max);
  bool boolean_or(std::string_view key, bool fallback);
  // An array of finite numbers; expected_size < 0 accepts any length.
  std::vector<double> numbers(std::string_view key, long expected_size = -1);

  // Throws naming the first field that no accessor asked for.
  void reject_unknown() const;

 private:
  const Value::Object* object_;
  std::string path_;
  std::vector<std::string> seen_;
};

}  // namespace treevo
