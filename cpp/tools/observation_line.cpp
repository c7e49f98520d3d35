#include "observation_line.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <system_error>

#include "errors.hpp"
#include "treevo/json_text.hpp"

namespace treevo::eval {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

[[noreturn]] void fail(std::size_t line_number, const std::string& problem) {
  throw InputError("stdin line " + std::to_string(line_number) + ": " + problem);
}

// The whole token as a finite double. A leading '+' is accepted (Python's
// float() takes it, std::from_chars does not); nan and inf are not, as no
// environment observes them and they usually mean a bug upstream. A value
// too small for a double reads as Python's float() reads it (1e-400 is 0.0,
// 1e-320 the nearest subnormal); one too large is an error.
double parse_number(std::string_view token, std::size_t line_number, std::size_t index) {
  const std::string_view digits =
      token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+' ? token.substr(1) : token;
  double value = 0.0;
  auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  // A short printable excerpt: the token may be megabytes long or hold a NUL.
  const std::string where = "value " + std::to_string(index + 1) + " '" + excerpt(token) + "'";
  if (error == std::errc::result_out_of_range && end == digits.data() + digits.size()) {
    // from_chars leaves `value` unset out of range; strtod (correctly
    // rounded, as float() is) tells underflow (finite) from overflow.
    const std::string copy(digits);
    value = std::strtod(copy.c_str(), nullptr);
    if (std::isfinite(value)) error = std::errc();
  }
  if (end != digits.data() + digits.size() || (error != std::errc() && error != std::errc::result_out_of_range))
    fail(line_number, where + " is not a number");
  if (error == std::errc::result_out_of_range) fail(line_number, where + " is out of range for a double");
  if (!std::isfinite(value)) fail(line_number, where + " is not a finite number");
  return value;
}

}  // namespace

void parse_observation(std::string_view line, std::size_t line_number, std::span<double> obs) {
  std::size_t count = 0;
  bool open_comma = false;  // a comma is waiting for the value after it
  std::size_t i = 0;
  while (i < line.size()) {
    const char c = line[i];
    if (is_space(c)) {
      ++i;
    } else if (c == ',') {
      if (count == 0 || open_comma)
        fail(line_number, "value " + std::to_string(count + 1) + " is empty (nothing before a comma)");
      open_comma = true;
      ++i;
    } else {
      const std::size_t start = i;
      while (i < line.size() && !is_space(line[i]) && line[i] != ',') ++i;
      const double value = parse_number(line.substr(start, i - start), line_number, count);
      if (count < obs.size()) obs[count] = value;
      ++count;
      open_comma = false;
    }
  }
  if (open_comma) fail(line_number, "value " + std::to_string(count + 1) + " is empty (the line ends with a comma)");
  if (count != obs.size())
    fail(line_number, "expected " + std::to_string(obs.size()) + " numbers (the policy's observation_dim), got " +
                          std::to_string(count));
}

}  // namespace treevo::eval
