#include "treevo/value.hpp"

#include <random>

#include "treevo/rng.hpp"

namespace treevo {

Value Value::numbers(std::span<const double> xs) {
  Array out;
  out.reserve(xs.size());
  for (double x : xs) out.emplace_back(x);
  return Value(std::move(out));
}

const Value* Value::find(std::string_view key) const {
  for (const auto& [name, value] : as_object())
    if (name == key) return &value;
  return nullptr;
}

std::string_view Value::type_name() const {
  switch (data_.index()) {
    case 0: return "null";
    case 1: return "a boolean";
    case 2: return "an integer";
    case 3: return "a number";
    case 4: return "a string";
    case 5: return "an array";
    default: return "an object";
  }
}

std::uint64_t entropy_seed() {
  std::random_device device;
  return (static_cast<std::uint64_t>(device()) << 32) ^ device();
}

}  // namespace treevo
