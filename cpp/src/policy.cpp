#include "treevo/policy.hpp"

#include <stdexcept>

#include "treevo/json_text.hpp"
#include "treevo/limits.hpp"
#include "treevo/spec_reader.hpp"

namespace treevo {

Policy::Policy(std::shared_ptr<Tree> tree, ActionSpace space, std::optional<std::string> env_id)
    : tree_(std::move(tree)), space_(std::move(space)), env_id_(std::move(env_id)) {
  if (!tree_) throw std::invalid_argument("a policy needs a tree, got none");
  if (tree_->outputs() != space_.tree_outputs())
    throw std::invalid_argument("the tree has " + std::to_string(tree_->outputs()) + " outputs, the " +
                                (space_.is_discrete() ? "discrete" : "box") + " action space needs " +
                                std::to_string(space_.tree_outputs()));
}

Value Policy::to_spec() const {
  return Value(Value::Object{{"format", kPolicyFormat},
                             {"version", tree_->has_axis_splits() ? kPolicyVersion : kPolicyVersionWithoutAxis},
                             {"observation_dim", tree_->inputs()},
                             {"action_space", space_.to_spec()},
                             {"env_id", env_id_ ? Value(*env_id_) : Value()},
                             {"tree", tree_->to_spec()}});
}

Policy Policy::from_spec(const Value& spec) {
  ObjectReader in(spec, "");
  const std::string format = in.string("format");
  if (format != kPolicyFormat)
    throw SpecError("format", std::string("expected \"") + kPolicyFormat + "\", got \"" + excerpt(format) + "\"");
  const auto version = in.integer("version", 0, 1 << 20);
  if (version < kPolicyVersionWithoutAxis || version > kPolicyVersion)
    throw SpecError("version", "this treevo reads versions " + std::to_string(kPolicyVersionWithoutAxis) + " to " +
                                   std::to_string(kPolicyVersion) + ", got " + std::to_string(version));
  const auto observation_dim = in.integer("observation_dim", 1, kMaxInputs);
  ActionSpace space = ActionSpace::from_spec(in.required("action_space"), "action_space");
  std::optional<std::string> env_id;
  if (const Value* id = in.optional("env_id")) {
    if (!id->is_string()) throw SpecError("env_id", "expected a string or null, got " + std::string(id->type_name()));
    env_id = id->as_string();
  }
  auto tree = std::make_shared<Tree>(Tree::from_spec(in.required("tree"), "tree"));
  in.reject_unknown();
  if (version < kPolicyVersion && tree->has_axis_splits())
    throw SpecError("version", "axis splits need version " + std::to_string(kPolicyVersion) + ", got " +
                                   std::to_string(version));
  if (tree->inputs() != observation_dim)
    throw SpecError("tree.inputs", "the tree takes " + std::to_string(tree->inputs()) +
                                       " inputs, observation_dim says " + std::to_string(observation_dim));
  if (tree->outputs() != space.tree_outputs())
    throw SpecError("tree", "the leaves have " + std::to_string(tree->outputs()) + " outputs, action_space needs " +
                                std::to_string(space.tree_outputs()));
  return Policy(std::move(tree), std::move(space), std::move(env_id));
}

}  // namespace treevo
