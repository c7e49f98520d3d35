#include "json_value.hpp"

#include <cstdint>
#include <limits>
#include <string>

#include "treevo/spec_reader.hpp"

namespace treevo::eval {

namespace {

Value convert(const nlohmann::ordered_json& json, int depth) {
  using Type = nlohmann::ordered_json::value_t;
  if (depth > kMaxJsonDepth)
    throw SpecError("", "the JSON is nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  switch (json.type()) {
    case Type::null:
      return Value();
    case Type::boolean:
      return Value(json.get<bool>());
    case Type::number_integer:
      return Value(json.get<std::int64_t>());
    case Type::number_unsigned: {
      // Python reads such a number as an int too large for int64 and hands it
      // over as a double; do the same so both readers see one spec.
      const auto u = json.get<std::uint64_t>();
      if (u <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
        return Value(static_cast<std::int64_t>(u));
      return Value(static_cast<double>(u));
    }
    case Type::number_float:
      return Value(json.get<double>());
    case Type::string:
      return Value(json.get<std::string>());
    case Type::array: {
      Value::Array out;
      out.reserve(json.size());
      for (const auto& item : json) out.push_back(convert(item, depth + 1));
      return Value(std::move(out));
    }
    case Type::object: {
      Value::Object out;
      out.reserve(json.size());
      for (const auto& [key, item] : json.items()) out.emplace_back(key, convert(item, depth + 1));
      return Value(std::move(out));
    }
    case Type::binary:
    case Type::discarded:
      break;  // the text parser never produces these
  }
  throw SpecError("", "unsupported JSON value");
}

}  // namespace

Value to_value(const nlohmann::ordered_json& json) { return convert(json, 0); }

}  // namespace treevo::eval
