#pragma once
// One observation per line of text, for --stdin: numbers separated by
// whitespace, or by commas (with optional whitespace around them).
#include <cstddef>
#include <span>
#include <string_view>

namespace treevo::eval {

// Parses `line` into `obs`, which must receive exactly obs.size() values.
// Throws InputError "stdin line N: ..." for an empty value between commas, a
// token that is not a finite number, or a wrong count of values.
void parse_observation(std::string_view line, std::size_t line_number, std::span<double> obs);

}  // namespace treevo::eval
