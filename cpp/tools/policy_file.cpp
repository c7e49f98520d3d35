#include "policy_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "json_value.hpp"
#include "treevo/json_text.hpp"
#include "treevo/limits.hpp"

namespace treevo::eval {

namespace {

std::string too_large(const std::string& path, const std::string& got) {
  return path + ": expected a policy file of at most " + std::to_string(kMaxPolicyFileBytes) + " bytes, got " + got;
}

// C stdio rather than iostreams: it reports why a read failed (errno), e.g.
// for a directory. Reads at most kMaxPolicyFileBytes + 1 bytes, so /dev/zero
// or a huge file is refused by size (the same words as Python's Policy.load).
std::string read_text(const std::string& path) {
  const auto fail = [&] { return std::runtime_error(path + ": cannot read the policy file: " + std::strerror(errno)); };
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw fail();
  struct stat info {};
  if (fstat(fileno(file.get()), &info) == 0 && S_ISREG(info.st_mode) && info.st_size > kMaxPolicyFileBytes)
    throw std::runtime_error(too_large(path, std::to_string(info.st_size)));
  std::string text;
  char chunk[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file.get())) > 0) {
    text.append(chunk, got);
    if (static_cast<std::int64_t>(text.size()) > kMaxPolicyFileBytes) throw std::runtime_error(too_large(path, "more"));
  }
  if (std::ferror(file.get())) throw fail();
  return text;
}

}  // namespace

Policy read_policy_file(const std::string& path) {
  const std::string text = read_text(path);
  try {
    check_json_text(text);  // BOM, UTF-8, nesting: as Python's reader checks them
    return Policy::from_spec(parse_json(text));
  } catch (const JsonSyntaxError& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  } catch (const std::invalid_argument& e) {  // SpecError, naming the field
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace treevo::eval
