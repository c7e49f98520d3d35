// libFuzzer target for the policy reader: bytes go through what treevo-eval
// does with a policy file's text (cpp/tools/policy_file.cpp: the size limit,
// check_json_text, parse_json, Policy::from_spec), and a policy that validates
// acts once on a zero observation. Refusals are the expected outcome; only a
// crash, a sanitizer report or an exception of another kind is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "json_value.hpp"
#include "treevo/json_text.hpp"
#include "treevo/limits.hpp"
#include "treevo/policy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (static_cast<std::int64_t>(size) > treevo::kMaxPolicyFileBytes) return 0;  // refused by size before reading
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    treevo::check_json_text(text);
    treevo::Policy policy = treevo::Policy::from_spec(treevo::eval::parse_json(text));
    const std::vector<double> obs(static_cast<std::size_t>(policy.tree().inputs()), 0.0);
    if (policy.action_space().is_discrete()) {
      (void)policy.act_discrete(obs.data());
    } else {
      std::vector<double> action(static_cast<std::size_t>(policy.action_space().tree_outputs()));
      policy.act_box(obs.data(), action.data());
    }
  } catch (const treevo::eval::JsonSyntaxError&) {
  } catch (const std::invalid_argument&) {  // SpecError: a field the reader refuses
  }
  return 0;
}
