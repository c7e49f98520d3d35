#pragma once
// Small builders for hand-written tree specs (the policy-file NODE format).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "treevo/value.hpp"

namespace treevo::testing {

inline Value node_spec(const char* function, int inputs, int outputs, const std::vector<double>& weights) {
  return Value::Object{{"function", function},
                       {"inputs", inputs},
                       {"outputs", outputs},
                       {"weights", Value::numbers(weights)}};
}

inline Value constant_leaf(int inputs, const std::vector<double>& outputs) {
  return node_spec("constant", inputs, static_cast<int>(outputs.size()), outputs);
}

// A linear split on w . x + bias >= 0; `weights` is w followed by the bias.
inline Value split_spec(const std::vector<double>& weights, Value left, Value right) {
  Value node = node_spec("linear", static_cast<int>(weights.size()) - 1, 1, weights);
  node.as_object().emplace_back("left", std::move(left));
  node.as_object().emplace_back("right", std::move(right));
  return node;
}

// The member `key` of an object, added as null when missing.
inline Value& field(Value& object, std::string_view key) {
  for (auto& [name, value] : object.as_object())
    if (name == key) return value;
  return object.as_object().emplace_back(std::string(key), Value()).second;
}

// The node reached by following child keys, e.g. at(spec, {"right", "left"}).
inline Value& at(Value& spec, const std::vector<std::string_view>& keys) {
  Value* v = &spec;
  for (std::string_view key : keys) v = &field(*v, key);
  return *v;
}

inline Value with(Value object, std::string_view key, Value value) {
  field(object, key) = std::move(value);
  return object;
}

inline void erase(Value& object, std::string_view key) {
  auto& members = object.as_object();
  std::erase_if(members, [&](const auto& kv) { return kv.first == key; });
}

}  // namespace treevo::testing
