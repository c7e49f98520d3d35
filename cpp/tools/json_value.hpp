#pragma once
// JSON text into treevo::Value, the plain spec every policy reader validates,
// through nlohmann-json's SAX parser: no DOM, no recursion per level (nesting
// is bounded by check_json_text first, and again here), and every value's
// path is known, so a number that overflows a double is reported by field.
// Plain data conversion only: what the data means is checked by
// Policy::from_spec, the same code Python's loader uses.
#include <stdexcept>
#include <string_view>

#include "treevo/value.hpp"

namespace treevo::eval {

// Objects keep their member order; integers stay integers (beyond int64 they
// become doubles, as in the Python binding); floats stay floats.
// Throws SpecError naming the field for a number beyond a double's range, and
// JsonSyntaxError ("parse error at line 3, column 5: ...") for invalid JSON.
Value parse_json(std::string_view text);

class JsonSyntaxError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace treevo::eval
