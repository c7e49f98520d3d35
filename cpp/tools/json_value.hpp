#pragma once
// nlohmann-json's DOM into treevo::Value, the plain spec every policy reader
// validates. Plain data conversion only: what the data means is checked by
// Policy::from_spec, the same code Python's loader uses.
#include <nlohmann/json.hpp>

#include "treevo/value.hpp"

namespace treevo::eval {

// Objects keep their member order; integers stay integers (beyond int64 they
// become doubles, as in the Python binding); floats stay floats. Nesting
// deeper than kMaxJsonDepth is rejected (SpecError) rather than recursed into.
inline constexpr int kMaxJsonDepth = 512;
Value to_value(const nlohmann::ordered_json& json);

}  // namespace treevo::eval
