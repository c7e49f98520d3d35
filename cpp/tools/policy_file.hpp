#pragma once
// Reading a policy file as Python writes it (Policy.save): JSON text through
// nlohmann-json into a spec, validated by Policy::from_spec.
#include <string>

#include "treevo/policy.hpp"

namespace treevo::eval {

// std::runtime_error whose message starts with the path and names the
// problem: an unreadable file, the line and column of a JSON syntax error, or
// the offending field (from the core's validation).
Policy read_policy_file(const std::string& path);

}  // namespace treevo::eval
