#include "treevo/tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "treevo/limits.hpp"
#include "treevo/spec_reader.hpp"

namespace treevo {

namespace {

constexpr double kInitLow = -1.0;
constexpr double kInitHigh = 1.0;

// All weights below `node`, fixed ones included, in 64 bits.
std::int64_t total_weights(const Node& node) {
  std::int64_t total = node.fn.num_weights();
  if (!node.is_leaf()) total += total_weights(*node.left) + total_weights(*node.right);
  return total;
}

// Sets parent pointers and subtree counts below `node` from its children.
void recount(Node* node) {
  node->subtree_nodes = 1;
  node->subtree_weights = node->fn.num_learnable();
  for (Node* child : {node->left.get(), node->right.get()}) {
    if (!child) continue;
    child->parent = node;
    recount(child);
    node->subtree_nodes += child->subtree_nodes;
    node->subtree_weights += child->subtree_weights;
  }
}

std::unique_ptr<Node> clone(const Node& node) {
  auto copy = std::make_unique<Node>(node.fn);
  copy->subtree_nodes = node.subtree_nodes;
  copy->subtree_weights = node.subtree_weights;
  if (!node.is_leaf()) {
    copy->left = clone(*node.left);
    copy->right = clone(*node.right);
    copy->left->parent = copy.get();
    copy->right->parent = copy.get();
  }
  return copy;
}

// N is Node or const Node, so one walk serves readers and writers.
template <class N, class Visit>
void preorder(N* node, Visit&& visit) {
  visit(node);
  if (!node->is_leaf()) {
    preorder(static_cast<N*>(node->left.get()), visit);
    preorder(static_cast<N*>(node->right.get()), visit);
  }
}

int depth_of(const Node& node) {
  return node.is_leaf() ? 0 : 1 + std::max(depth_of(*node.left), depth_of(*node.right));
}

// The node at a pre-order index, found through the subtree counts.
Node* node_at(Node* root, int index) {
  if (index < 0 || index >= root->subtree_nodes)
    throw std::out_of_range("node index " + std::to_string(index) + " is out of range for a tree of " +
                            std::to_string(root->subtree_nodes) + " nodes");
  Node* node = root;
  while (index > 0) {
    --index;  // step past `node` itself
    if (index < node->left->subtree_nodes) {
      node = node->left.get();
    } else {
      index -= node->left->subtree_nodes;
      node = node->right.get();
    }
  }
  return node;
}

// The pre-order index of the leaf reached from `root` going left at every
// internal node where go_left(node) holds (asked once per node, root first).
template <class GoLeft>
int descend(const Node& root, GoLeft&& go_left) {
  const Node* node = &root;
  int index = 0;
  while (!node->is_leaf()) {
    if (go_left(*node)) {
      index += 1;
      node = node->left.get();
    } else {
      index += 1 + node->left->subtree_nodes;
      node = node->right.get();
    }
  }
  return index;
}

struct NodeShape {
  int inputs;
  int outputs;  // of the leaves; -1 until the first leaf is read
  std::int64_t weights = 0;  // of the nodes read so far, against kMaxTreeWeights
};

std::unique_ptr<Node> node_from_spec(const Value& spec, const std::string& path, NodeShape& shape, int depth) {
  if (depth > kMaxTreeDepth)
    throw SpecError(path, "the tree is deeper than " + std::to_string(kMaxTreeDepth) + " levels");
  ObjectReader in(spec, path);
  const FunctionKind kind =
      parse_function_kind(in.string_choice("function", {"constant", "linear", "perceptron", "axis"}));
  const auto inputs = static_cast<int>(in.integer("inputs", 1, kMaxInputs));
  const auto outputs = static_cast<int>(in.integer("outputs", 1, kMaxOutputs));
  if (shape.inputs < 0) shape.inputs = inputs;
  if (inputs != shape.inputs)
    throw SpecError(join_path(path, "inputs"), "every node must take the tree's " + std::to_string(shape.inputs) +
                                                   " inputs, got " + std::to_string(inputs));
  // Sizes before allocation: the weight count is checked in 64 bits, against
  // the node's limit and what is left of the tree's.
  if (const std::string problem = shape_problem(kind, inputs, outputs); !problem.empty())
    throw SpecError(join_path(path, problem.substr(0, problem.find(':'))), problem.substr(problem.find(": ") + 2));
  shape.weights += weight_count(kind, inputs, outputs);
  if (shape.weights > kMaxTreeWeights)
    throw SpecError(join_path(path, "weights"), "expected at most " + std::to_string(kMaxTreeWeights) +
                                                    " weights in a tree, got " + std::to_string(shape.weights) +
                                                    " up to this node");
  Function fn(kind, inputs, outputs);
  if (kind == FunctionKind::axis) {
    const auto feature = in.integer("feature", 0, inputs - 1);
    fn.set_feature(static_cast<int>(feature));
  }
  fn.set_weights(in.numbers("weights", fn.num_weights()));
  fn.set_learnable(in.boolean_or("learnable", true));
  fn.set_activations(static_cast<std::uint64_t>(
      in.integer_or("activations", 0, 0, std::numeric_limits<std::int64_t>::max())));
  if (in.optional("range")) {
    const auto bounds = in.numbers("range", 2);
    if (bounds[0] > bounds[1])
      throw SpecError(join_path(path, "range"), "expected [low, high] with low <= high, got [" +
                                                    std::to_string(bounds[0]) + ", " + std::to_string(bounds[1]) + "]");
    fn.set_range(OutputRange{bounds[0], bounds[1]});
  }
  const bool has_left = in.optional("left") != nullptr;
  const bool has_right = in.optional("right") != nullptr;
  in.reject_unknown();
  if (has_left != has_right)
    throw SpecError(path, std::string("a node has two children or none, this one has only \"") +
                              (has_left ? "left" : "right") + "\"");

  auto node = std::make_unique<Node>(std::move(fn));
  if (has_left) {
    if (kind != FunctionKind::linear && kind != FunctionKind::axis)
      throw SpecError(join_path(path, "function"), "an internal node splits on a linear or axis function, got \"" +
                                                       std::string(to_string(kind)) + "\"");
    if (outputs != 1)
      throw SpecError(join_path(path, "outputs"),
                      "an internal node's split has 1 output, got " + std::to_string(outputs));
    node->left = node_from_spec(*spec.find("left"), join_path(path, "left"), shape, depth + 1);
    node->right = node_from_spec(*spec.find("right"), join_path(path, "right"), shape, depth + 1);
  } else {
    if (kind == FunctionKind::axis)
      throw SpecError(join_path(path, "function"), "an axis function only splits; a leaf is \"constant\", "
                                                   "\"linear\" or \"perceptron\"");
    if (shape.outputs < 0) shape.outputs = outputs;
    if (outputs != shape.outputs)
      throw SpecError(join_path(path, "outputs"), "every leaf must have the same number of outputs (" +
                                                      std::to_string(shape.outputs) + "), got " +
                                                      std::to_string(outputs));
  }
  return node;
}

Value node_to_spec(const Node& node) {
  const Function& fn = node.fn;
  Value::Object out{{"function", std::string(to_string(fn.kind()))},
                    {"inputs", fn.inputs()},
                    {"outputs", fn.outputs()}};
  if (fn.kind() == FunctionKind::axis) out.emplace_back("feature", fn.feature());
  out.emplace_back("weights", Value::numbers(fn.weights()));
  out.emplace_back("learnable", fn.learnable());
  out.emplace_back("activations", fn.activations());
  if (fn.range()) out.emplace_back("range", Value::numbers(std::vector<double>{fn.range()->low, fn.range()->high}));
  if (!node.is_leaf()) {
    out.emplace_back("left", node_to_spec(*node.left));
    out.emplace_back("right", node_to_spec(*node.right));
  }
  return Value(std::move(out));
}

}  // namespace

std::string_view to_string(GrowthStrategy strategy) {
  return strategy == GrowthStrategy::random ? "random" : "most-activated";
}

GrowthStrategy parse_growth_strategy(std::string_view name) {
  if (name == "random") return GrowthStrategy::random;
  if (name == "most-activated") return GrowthStrategy::most_activated;
  throw std::invalid_argument("unknown growth strategy \"" + std::string(name) +
                              "\": expected \"random\" or \"most-activated\"");
}

Tree::Tree(int inputs, int outputs, FunctionKind leaf, FunctionKind split, std::uint64_t seed) {
  set_split_kind(split);
  if (leaf == FunctionKind::axis)
    throw std::invalid_argument("leaf must be \"constant\", \"linear\" or \"perceptron\", got \"axis\": "
                                "an axis function only splits");
  Rng rng(seed);
  Function fn(leaf, inputs, outputs);
  fn.randomize(rng, kInitLow, kInitHigh);
  root_ = std::make_unique<Node>(std::move(fn));
  recount(root_.get());
  allocate_scratch();
}

Tree::Tree(std::unique_ptr<Node> root, FunctionKind split) : root_(std::move(root)), split_(split) {
  if (!root_) throw std::invalid_argument("a tree needs a root node, got none");
  if (const std::int64_t total = total_weights(*root_); total > kMaxTreeWeights)
    throw std::invalid_argument("weights: expected at most " + std::to_string(kMaxTreeWeights) +
                                " weights in a tree, got " + std::to_string(total));
  recount(root_.get());
  allocate_scratch();
}

void Tree::set_split_kind(FunctionKind split) {
  if (split != FunctionKind::linear && split != FunctionKind::axis)
    throw std::invalid_argument("split must be \"linear\" or \"axis\", got \"" + std::string(to_string(split)) +
                                "\": a split goes left when its value is >= 0, which a constant "
                                "never changes and a perceptron (always > 0) always does");
  split_ = split;
}

bool Tree::has_axis_splits() const {
  bool found = false;
  preorder(static_cast<const Node*>(root_.get()),
           [&](const Node* n) { found = found || (!n->is_leaf() && n->fn.kind() == FunctionKind::axis); });
  return found;
}

Tree::Tree(const Tree& other) : root_(clone(*other.root_)), split_(other.split_) { allocate_scratch(); }

Tree& Tree::operator=(const Tree& other) {
  if (this != &other) *this = Tree(other);
  return *this;
}

void Tree::allocate_scratch() {
  const Node* node = root_.get();
  while (!node->is_leaf()) node = node->left.get();
  outputs_ = node->fn.outputs();
  input_.setZero(inputs());
  output_.setZero(outputs_);
}

int Tree::depth() const { return depth_of(*root_); }

const Eigen::VectorXd& Tree::activate(const Eigen::Ref<const Eigen::VectorXd>& obs) { return activate(obs.data()); }

const Eigen::VectorXd& Tree::activate(const double* obs) {
  Node* node = root_.get();
  while (!node->is_leaf()) node = node->fn.evaluate_first(obs) >= 0.0 ? node->left.get() : node->right.get();
  node->fn.evaluate(obs, output_.data());
  return output_;
}

const Eigen::VectorXd& Tree::activate(const float* obs) {
  input_ = Eigen::Map<const Eigen::VectorXf>(obs, inputs()).cast<double>();
  return activate(input_.data());
}

const Eigen::VectorXd& Tree::activate(std::span<const double> obs) {
  if (static_cast<int>(obs.size()) != inputs())
    throw std::invalid_argument("the observation has " + std::to_string(obs.size()) + " values, the tree takes " +
                                std::to_string(inputs()));
  return activate(obs.data());
}

int Tree::leaf_index(const Eigen::Ref<const Eigen::VectorXd>& obs) const {
  return descend(*root_, [&](const Node& node) { return node.fn.first_output(obs) >= 0.0; });
}

Eigen::VectorXd Tree::get_weights() const {
  Eigen::VectorXd out(num_weights());
  std::span<double> rest(out.data(), static_cast<std::size_t>(out.size()));
  preorder(static_cast<const Node*>(root_.get()), [&](const Node* n) { rest = n->fn.put_weights(rest); });
  return out;
}

void Tree::set_weights(std::span<const double> weights) {
  if (static_cast<int>(weights.size()) != num_weights())
    throw std::invalid_argument("the tree has " + std::to_string(num_weights()) + " learnable weights, got " +
                                std::to_string(weights.size()));
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!std::isfinite(weights[i]))
      throw std::invalid_argument("weights[" + std::to_string(i) + "] is not finite (" + std::to_string(weights[i]) +
                                  "); the tree is unchanged");
  std::span<const double> rest = weights;
  preorder(root_.get(), [&](Node* n) { rest = n->fn.take_weights(rest); });
}

void Tree::fold_input_scaling(std::span<double> weights, std::span<const double> shift,
                              std::span<const double> scale) const {
  if (static_cast<int>(weights.size()) != num_weights())
    throw std::invalid_argument("the tree has " + std::to_string(num_weights()) + " learnable weights, got " +
                                std::to_string(weights.size()));
  const auto n = static_cast<std::size_t>(inputs());
  if (shift.size() != n || scale.size() != n)
    throw std::invalid_argument("the tree reads " + std::to_string(n) + " inputs; got " +
                                std::to_string(shift.size()) + " shifts and " + std::to_string(scale.size()) +
                                " scales");
  std::size_t offset = 0;
  preorder(static_cast<const Node*>(root_.get()), [&](const Node* node) {
    const Function& fn = node->fn;
    if (!fn.learnable()) return;
    if (fn.kind() == FunctionKind::axis) {
      // z[f] - t with z = (x - shift) * scale is >= 0 where x[f] >= shift[f] + t / scale[f]. An
      // input read as 0 (scale 0) makes the split constant: -t >= 0 always or never, which the
      // largest finite threshold of either sign keeps for every finite observation.
      const auto f = static_cast<std::size_t>(fn.feature());
      double& t = weights[offset];
      t = scale[f] > 0 ? shift[f] + t / scale[f]
                       : (t <= 0 ? -std::numeric_limits<double>::max() : std::numeric_limits<double>::max());
    } else if (fn.kind() != FunctionKind::constant) {
      // W (z) + b with z = (x - shift) * scale is (W * scale) x + (b - (W * scale) shift).
      double* w = weights.data() + offset;
      double* bias = w + static_cast<std::size_t>(fn.outputs()) * n;
      for (int o = 0; o < fn.outputs(); ++o) {
        double* row = w + static_cast<std::size_t>(o) * n;
        for (std::size_t i = 0; i < n; ++i) {
          row[i] *= scale[i];
          bias[o] -= row[i] * shift[i];
        }
      }
    }
    offset += static_cast<std::size_t>(fn.num_weights());
  });
}

void Tree::fold_leaf_outputs(std::span<double> weights, double scale, double offset) const {
  if (static_cast<int>(weights.size()) != num_weights())
    throw std::invalid_argument("the tree has " + std::to_string(num_weights()) + " learnable weights, got " +
                                std::to_string(weights.size()));
  std::size_t offset_in_flat = 0;
  preorder(static_cast<const Node*>(root_.get()), [&](const Node* node) {
    const Function& fn = node->fn;
    if (!fn.learnable()) return;
    if (node->is_leaf()) {
      if (fn.kind() == FunctionKind::perceptron)
        throw std::invalid_argument("leaf outputs fold only into linear and constant leaves, not perceptrons");
      // Constant: every weight is an output. Linear: W scales, and so does b before the offset.
      double* w = weights.data() + offset_in_flat;
      const std::size_t n = static_cast<std::size_t>(fn.num_weights());
      const std::size_t biases = fn.kind() == FunctionKind::constant ? 0 : n - static_cast<std::size_t>(fn.outputs());
      for (std::size_t i = 0; i < n; ++i) w[i] = scale * w[i] + (i >= biases ? offset : 0.0);
    }
    offset_in_flat += static_cast<std::size_t>(fn.num_weights());
  });
}

std::vector<Tree::WeightRole> Tree::weight_roles() const {
  std::vector<WeightRole> roles;
  roles.reserve(static_cast<std::size_t>(num_weights()));
  preorder(static_cast<const Node*>(root_.get()), [&](const Node* node) {
    const Function& fn = node->fn;
    if (!fn.learnable()) return;
    const int matrix =
        fn.kind() == FunctionKind::constant || fn.kind() == FunctionKind::axis ? 0 : fn.outputs() * fn.inputs();
    for (int i = 0; i < fn.num_weights(); ++i)
      roles.push_back(fn.kind() == FunctionKind::constant ? WeightRole::constant
                      : i < matrix                        ? WeightRole::input_term
                                                          : WeightRole::bias);
  });
  return roles;
}

std::vector<int> Tree::axis_features() const {
  std::vector<int> features;
  features.reserve(static_cast<std::size_t>(num_weights()));
  preorder(static_cast<const Node*>(root_.get()), [&](const Node* node) {
    const Function& fn = node->fn;
    if (!fn.learnable()) return;
    const int feature = fn.kind() == FunctionKind::axis ? fn.feature() : -1;
    features.insert(features.end(), static_cast<std::size_t>(fn.num_weights()), feature);
  });
  return features;
}

int Tree::pick_random_leaf(Rng& rng) const {
  return descend(*root_, [&](const Node&) { return rng.uniform01() >= 0.5; });
}

int Tree::most_activated_leaf() const {
  int best = -1;
  std::uint64_t best_count = 0;
  int index = 0;
  preorder(root_.get(), [&](const Node* n) {
    if (n->is_leaf() && (best < 0 || n->fn.activations() > best_count)) {
      best = index;
      best_count = n->fn.activations();
    }
    ++index;
  });
  return best;
}

GrowthMap Tree::add_node(Rng& rng, GrowthStrategy strategy) {
  const int leaf = strategy == GrowthStrategy::random ? pick_random_leaf(rng) : most_activated_leaf();
  return add_node_at(leaf, rng);
}

GrowthMap Tree::add_node_at(int leaf_index, Rng& rng) {
  Node* leaf = node_at(root_.get(), leaf_index);
  if (!leaf->is_leaf())
    throw std::invalid_argument("node " + std::to_string(leaf_index) + " is not a leaf; growth inserts at a leaf");
  // A grown tree stays within what every reader accepts (treevo/limits.hpp),
  // so whatever training grows can be saved and read back.
  int leaf_depth = 0;
  for (const Node* up = leaf->parent; up != nullptr; up = up->parent) ++leaf_depth;
  if (leaf_depth + 1 > kMaxTreeDepth)
    throw std::invalid_argument("cannot grow at node " + std::to_string(leaf_index) + ": the tree would be " +
                                std::to_string(leaf_depth + 1) + " levels deep, at most " +
                                std::to_string(kMaxTreeDepth) + " are allowed");
  const bool fresh_split = leaf->parent == nullptr || split_ == FunctionKind::axis;
  const std::int64_t grown = total_weights(*root_) + leaf->fn.num_weights() +
                             (fresh_split ? weight_count(split_, inputs(), 1) : leaf->parent->fn.num_weights());
  if (grown > kMaxTreeWeights)
    throw std::invalid_argument("cannot grow at node " + std::to_string(leaf_index) + ": the tree would have " +
                                std::to_string(grown) + " weights, at most " + std::to_string(kMaxTreeWeights) +
                                " are allowed");

  // Where each node's weights start in the old flat vector.
  std::unordered_map<const Node*, std::int64_t> old_offset;
  std::int64_t offset = 0;
  preorder(root_.get(), [&](const Node* n) {
    old_offset[n] = offset;
    offset += n->fn.num_learnable();
  });

  Node* old_parent = leaf->parent;
  std::unique_ptr<Node> parent;
  if (fresh_split) {
    // An axis split tests a feature drawn here, once: which one is structure, not a weight.
    Function split(split_, inputs(), 1);
    if (split_ == FunctionKind::axis)
      split.set_feature(std::min(inputs() - 1, static_cast<int>(rng.uniform01() * inputs())));
    split.randomize(rng, kInitLow, kInitHigh);
    split.set_activations(leaf->fn.activations());
    parent = std::make_unique<Node>(std::move(split));
  } else {
    // Both children of the new node compute the same function, so any split
    // keeps the policy; the old parent's split is the thesis' choice.
    parent = std::make_unique<Node>(old_parent->fn);
  }
  Node* const inserted = parent.get();
  auto sibling = std::make_unique<Node>(leaf->fn);
  sibling->fn.set_activations(0);
  sibling->subtree_weights = sibling->fn.num_learnable();
  Node* const copy = sibling.get();

  // Hang the new parent where the leaf was, the leaf on its old side.
  const bool leaf_was_left = old_parent == nullptr || old_parent->left.get() == leaf;
  std::unique_ptr<Node>& slot = old_parent == nullptr ? root_ : (leaf_was_left ? old_parent->left : old_parent->right);
  std::unique_ptr<Node> leaf_owner = std::move(slot);
  inserted->parent = old_parent;
  leaf_owner->parent = inserted;
  copy->parent = inserted;
  if (leaf_was_left) {
    inserted->left = std::move(leaf_owner);
    inserted->right = std::move(sibling);
  } else {
    inserted->left = std::move(sibling);
    inserted->right = std::move(leaf_owner);
  }
  slot = std::move(parent);

  inserted->subtree_nodes = 3;
  inserted->subtree_weights = inserted->fn.num_learnable() + 2 * leaf->fn.num_learnable();
  const int added_weights = inserted->fn.num_learnable() + copy->fn.num_learnable();
  for (Node* up = old_parent; up != nullptr; up = up->parent) {
    up->subtree_nodes += 2;
    up->subtree_weights += added_weights;
  }

  GrowthMap map;
  map.reserve(static_cast<std::size_t>(num_weights()));
  preorder(root_.get(), [&](const Node* n) {
    std::int64_t source = -1;
    if (n == copy) source = old_offset.at(leaf);
    else if (n == inserted) source = fresh_split ? -1 : old_offset.at(old_parent);
    else source = old_offset.at(n);
    for (int k = 0; k < n->fn.num_learnable(); ++k) map.push_back(source < 0 ? -1 : source + k);
  });
  return map;
}

std::vector<std::uint64_t> Tree::activation_counts() const {
  std::vector<std::uint64_t> out;
  out.reserve(static_cast<std::size_t>(num_nodes()));
  preorder(root_.get(), [&](const Node* n) { out.push_back(n->fn.activations()); });
  return out;
}

void Tree::reset_activation_counts() {
  preorder(root_.get(), [](Node* n) { n->fn.set_activations(0); });
}

std::vector<const Node*> Tree::nodes_preorder() const {
  std::vector<const Node*> out;
  preorder(root_.get(), [&](const Node* n) { out.push_back(n); });
  return out;
}

Value Tree::to_spec() const { return node_to_spec(*root_); }

Tree Tree::from_spec(const Value& spec, const std::string& path) {
  NodeShape shape{-1, -1};
  try {
    std::unique_ptr<Node> root = node_from_spec(spec, path, shape, 0);
    const FunctionKind split = root->is_leaf() ? FunctionKind::linear : root->fn.kind();
    return Tree(std::move(root), split);
  } catch (const SpecError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw SpecError(path, e.what());
  }
}

}  // namespace treevo
