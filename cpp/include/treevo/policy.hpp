#pragma once
// A tree with the action space it acts in: the content of a policy file.
#include <memory>
#include <optional>
#include <string>

#include "treevo/action_space.hpp"
#include "treevo/tree.hpp"
#include "treevo/value.hpp"

namespace treevo {

inline constexpr const char* kPolicyFormat = "treevo-policy";
// Version 2 added axis splits ("function": "axis" with a "feature"); a policy
// without them is written as version 1, which every treevo reads.
inline constexpr int kPolicyVersion = 2;
inline constexpr int kPolicyVersionWithoutAxis = 1;

class Policy {
 public:
  // The tree's outputs must match the space (std::invalid_argument otherwise).
  Policy(std::shared_ptr<Tree> tree, ActionSpace space, std::optional<std::string> env_id = std::nullopt);

  Tree& tree() { return *tree_; }
  const Tree& tree() const { return *tree_; }
  const std::shared_ptr<Tree>& shared_tree() const { return tree_; }
  const ActionSpace& action_space() const { return space_; }
  const std::optional<std::string>& env_id() const { return env_id_; }

  template <class Scalar>
  std::int64_t act_discrete(const Scalar* obs) {
    return space_.decode_discrete(tree_->activate(obs));
  }
  template <class Scalar>
  void act_box(const Scalar* obs, double* action) {
    space_.decode_box(tree_->activate(obs), action);
  }

  // The whole policy file: format, version, observation_dim, action_space,
  // env_id, tree.
  Value to_spec() const;
  static Policy from_spec(const Value& spec);

 private:
  std::shared_ptr<Tree> tree_;
  ActionSpace space_;
  std::optional<std::string> env_id_;
};

}  // namespace treevo
