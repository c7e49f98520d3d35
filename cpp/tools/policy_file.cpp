#include "policy_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "json_value.hpp"

namespace treevo::eval {

namespace {

// C stdio rather than iostreams: it reports why a read failed (errno), e.g.
// for a directory.
std::string read_text(const std::string& path) {
  const auto fail = [&] { return std::runtime_error(path + ": cannot read the policy file: " + std::strerror(errno)); };
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw fail();
  std::string text;
  char chunk[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file.get())) > 0) text.append(chunk, got);
  if (std::ferror(file.get())) throw fail();
  return text;
}

// nlohmann's message without its "[json.exception.parse_error.101] " tag:
// "parse error at line 3, column 5: syntax error while parsing ...".
std::string describe(const nlohmann::ordered_json::parse_error& e) {
  const std::string what = e.what();
  const auto tag_end = what.find("] ");
  return tag_end == std::string::npos ? what : what.substr(tag_end + 2);
}

}  // namespace

Policy read_policy_file(const std::string& path) {
  const std::string text = read_text(path);
  nlohmann::ordered_json json;
  try {
    json = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::ordered_json::parse_error& e) {
    throw std::runtime_error(path + ": not valid JSON: " + describe(e));
  }
  try {
    return Policy::from_spec(to_value(json));
  } catch (const std::invalid_argument& e) {  // SpecError, naming the field
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace treevo::eval
