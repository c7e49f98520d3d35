#include "treevo/json_text.hpp"

#include <cstdint>
#include <cstdio>
#include <string>

#include "treevo/limits.hpp"
#include "treevo/spec_reader.hpp"

namespace treevo {

namespace {

// The length of the well-formed UTF-8 sequence at text[i], or 0 (overlong
// forms, surrogates and code points beyond U+10FFFF are ill-formed, as for
// Python's decoder).
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char low = 0x80, high = 0xBF;  // the allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c == 0xE0) n = 3, low = 0xA0;
  else if (c == 0xED) n = 3, high = 0x9F;
  else if (c >= 0xE1 && c <= 0xEF) n = 3;
  else if (c == 0xF0) n = 4, low = 0x90;
  else if (c >= 0xF1 && c <= 0xF3) n = 4;
  else if (c == 0xF4) n = 4, high = 0x8F;
  else return 0;
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::string excerpt(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t chars = 0, i = 0;
  for (; i < text.size() && chars < max_chars; ++chars) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_sequence(text, i);
    if (n > 1) {
      out.append(text.substr(i, n));
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (n == 1 && c >= 0x20 && c != 0x7F) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(c));
      out += hex;
    }
    i += n > 0 ? n : 1;
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string_view nesting_problem() {
  static const std::string problem =
      "expected at most " + std::to_string(kMaxNesting) + " nested levels of objects and arrays, got more";
  return problem;
}

void check_json_text(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF"))
    throw SpecError("", "expected JSON text without a byte order mark, got a UTF-8 BOM (EF BB BF) at the start");
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(static_cast<unsigned char>(text[i])));
      throw SpecError("", std::string("expected UTF-8 text, got byte ") + hex + " at line " + std::to_string(line) +
                              ", column " + std::to_string(i - line_start + 1));
    }
    if (text[i] == '\n') ++line, line_start = i + 1;
    i += n;
  }

  // Depth of objects and arrays outside strings; the top-level member (or
  // element) the scan is under names the field.
  int depth = 0;
  bool top_is_array = false;
  std::size_t top_index = 0;
  std::string_view top_key, last_string;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      const std::size_t start = ++i;
      while (i < text.size() && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
      last_string = text.substr(start, std::min(i, text.size()) - start);
    } else if (c == ':') {
      if (depth == 1) top_key = last_string;
    } else if (c == ',') {
      if (depth == 1) ++top_index;
    } else if (c == '{' || c == '[') {
      if (depth == 0) top_is_array = c == '[';
      if (++depth > kMaxNesting)
        throw SpecError(top_is_array ? "[" + std::to_string(top_index) + "]" : excerpt(top_key),
                        std::string(nesting_problem()));
    } else if (c == '}' || c == ']') {
      if (depth > 0) --depth;
    }
  }
}

}  // namespace treevo
