#include "treevo/json_text.hpp"

#include <cstdint>
#include <cstdio>
#include <string>
#include <unordered_set>
#include <vector>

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

unsigned hex4(std::string_view s) {
  unsigned value = 0;
  for (const char c : s) {
    const int digit = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10
                    : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
    if (digit < 0) return 0x110000;  // not a \u escape: the parser refuses it
    value = value * 16 + static_cast<unsigned>(digit);
  }
  return value;
}

// A key as the parsers compare keys, for the keys a policy has (all ASCII): escapes decoded, so
// "a\u0062" is "ab". Other bytes stand for themselves, apart from every escape: a key beyond
// ASCII is an unknown field to every reader anyway.
std::u32string decoded(std::string_view raw) {
  std::u32string out;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const auto byte = static_cast<unsigned char>(raw[i]);
    if (byte != '\\' || i + 1 == raw.size()) {
      out += byte < 0x80 ? char32_t{byte} : char32_t{0x110000u + byte};
    } else if (raw[++i] == 'u' && i + 4 < raw.size()) {
      out += hex4(raw.substr(i + 1, 4));
      i += 4;
    } else {
      const std::size_t k = std::string_view("bfnrt").find(raw[i]);
      out += static_cast<char32_t>(k == std::string_view::npos ? raw[i] : "\b\f\n\r\t"[k]);
    }
  }
  return out;
}

// One object or array the scan is inside.
struct Level {
  explicit Level(bool is_object) : object(is_object) {}
  bool object;
  std::size_t index = 0;                  // an array's element the scan is in
  std::string_view key;                   // an object's member the scan is in, as written
  std::unordered_set<std::u32string> keys;  // an object's keys so far
};

// The field path of the innermost object, as the policy reader names fields.
std::string path_of(const std::vector<Level>& levels) {
  std::string path;
  for (std::size_t d = 0; d + 1 < levels.size(); ++d)
    path = levels[d].object ? join_path(path, excerpt(levels[d].key)) : join_path(path, levels[d].index);
  return path;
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

  // Objects and arrays outside strings: their depth, and each object's keys,
  // since Python's reader keeps a duplicated key's last value and
  // treevo-eval's its first, so a file with one would be two policies. The
  // top-level member (or element) the scan is under names a nesting error.
  std::vector<Level> levels;
  std::string_view last_string;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      const std::size_t start = ++i;
      while (i < text.size() && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
      last_string = text.substr(start, std::min(i, text.size()) - start);
    } else if (c == ':') {
      if (levels.empty() || !levels.back().object) continue;  // not JSON: the parser says so
      Level& level = levels.back();
      if (!level.keys.insert(decoded(last_string)).second)
        throw SpecError(path_of(levels), "expected each key once in an object, got \"" + excerpt(last_string) +
                                             "\" twice");
      level.key = last_string;
    } else if (c == ',') {
      if (!levels.empty() && !levels.back().object) ++levels.back().index;
    } else if (c == '{' || c == '[') {
      if (levels.size() == static_cast<std::size_t>(kMaxNesting)) {
        const Level& top = levels.front();
        throw SpecError(top.object ? excerpt(top.key) : "[" + std::to_string(top.index) + "]",
                        std::string(nesting_problem()));
      }
      levels.emplace_back(c == '{');
    } else if (c == '}' || c == ']') {
      if (!levels.empty()) levels.pop_back();
    }
  }
}

}  // namespace treevo
