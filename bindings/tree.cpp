#include "treevo/tree.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "observation.hpp"
#include "treevo/render.hpp"
#include "value_caster.hpp"

namespace treevo::bindings {

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

template <class Vector>
py::array_t<double> to_array(const Vector& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

// Any integer vector as int64 (growth maps, activation counts, axis features).
template <class Int>
py::array_t<std::int64_t> to_int_array(const std::vector<Int>& v) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

RenderOptions render_options(std::optional<std::vector<std::string>> names, int precision,
                             std::optional<ActionSpace> actions, std::optional<std::vector<std::string>> action_names) {
  return RenderOptions{names.value_or(std::vector<std::string>{}), precision, std::move(actions),
                       action_names.value_or(std::vector<std::string>{})};
}

template <class Array>
py::array_t<double> activate(Tree& tree, const Array& obs) {
  check_observation(obs, tree.inputs());
  return to_array(tree.activate(obs.data()));
}

template <class Array>
py::array_t<double> activate_batch(Tree& tree, const Array& obs) {
  const py::ssize_t rows = check_batch(obs, tree.inputs());
  py::array_t<double> out({rows, static_cast<py::ssize_t>(tree.outputs())});
  const auto* in = obs.data();
  double* dst = out.mutable_data();
  {
    py::gil_scoped_release release;
    tree.activate_batch(in, rows, dst);
  }
  return out;
}

using WeightRows = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A copy of one weight vector, or of each row of a 2-D array, rewritten by `fold`.
template <class Fold>
py::array_t<double> fold_rows(const WeightRows& weights, Fold&& fold) {
  if (weights.ndim() != 1 && weights.ndim() != 2)
    throw std::invalid_argument("weights must be one weight vector or a 2-D array of them, got " +
                                std::to_string(weights.ndim()) + " dimensions");
  py::array_t<double> out(std::vector<py::ssize_t>(weights.shape(), weights.shape() + weights.ndim()));
  std::copy_n(weights.data(), weights.size(), out.mutable_data());
  const py::ssize_t width = weights.shape(weights.ndim() - 1);
  for (py::ssize_t r = 0; r < weights.size() / std::max<py::ssize_t>(width, 1); ++r)
    fold(std::span<double>(out.mutable_data() + r * width, static_cast<std::size_t>(width)));
  return out;
}

}  // namespace

void init_tree(py::module_& m) {
  py::class_<Tree, std::shared_ptr<Tree>> cls(m, "Tree", R"doc(
A full binary tree policy: splits at internal nodes (linear: go left when
W x + b >= 0; axis: when x[feature] >= threshold), leaf functions that produce
the output.

Tree(inputs, outputs, leaf="perceptron", split="linear", seed=None) is a single
leaf whose weights are drawn uniformly in [-1, 1] from `seed` (from the
operating system when None).
)doc");
  cls.def(py::init([](int inputs, int outputs, const std::string& leaf, const std::string& split,
                      std::optional<std::uint64_t> seed) {
            return std::make_shared<Tree>(inputs, outputs, parse_function_kind(leaf), parse_function_kind(split),
                                          seed.value_or(entropy_seed()));
          }),
          "inputs"_a, "outputs"_a, "leaf"_a = "perceptron", "split"_a = "linear", "seed"_a = py::none());

  cls.def_property(
      "split", [](const Tree& t) { return std::string(to_string(t.split_kind())); },
      [](Tree& t, const std::string& split) { t.set_split_kind(parse_function_kind(split)); },
      "The split kind growth creates: \"linear\" or \"axis\" (a tree read from a dict keeps its root's, "
      "else \"linear\").");
  cls.def_property_readonly("inputs", &Tree::inputs, "Length of an observation.");
  cls.def_property_readonly("outputs", &Tree::outputs, "Length of a leaf output.");
  cls.def_property_readonly("num_nodes", &Tree::num_nodes);
  cls.def_property_readonly("num_leaves", &Tree::num_leaves);
  cls.def_property_readonly("num_weights", &Tree::num_weights, "Length of the flat learnable weight vector.");
  cls.def_property_readonly("depth", &Tree::depth, "Edges on the longest root-to-leaf path (0 for one leaf).");

  cls.def("get_weights", [](const Tree& t) { return to_array(t.get_weights()); },
          "The learnable weights as one float64 vector, pre-order over nodes.");
  cls.def(
      "set_weights",
      [](Tree& t, const py::array_t<double, py::array::c_style | py::array::forcecast>& w) {
        if (w.ndim() != 1)
          throw std::invalid_argument("weights must be a 1-D array, got " + std::to_string(w.ndim()) + " dimensions");
        t.set_weights(std::span<const double>(w.data(), static_cast<std::size_t>(w.shape(0))));
      },
      "weights"_a, "Sets all learnable weights; a wrong length or a non-finite value raises and changes nothing.");

  def_observation_method(cls, "activate", [](Tree& t, const auto& obs) { return activate(t, obs); },
                         "The leaf output for one observation (float32 or float64, read in place).");
  def_observation_method(cls, "activate_batch", [](Tree& t, const auto& obs) { return activate_batch(t, obs); },
                         "Leaf outputs (n, outputs) for observations (n, inputs); releases the GIL.");
  cls.def(
      "leaf_index",
      [](const Tree& t, const Float64Array& obs) {
        check_observation(obs, t.inputs());
        return t.leaf_index(Eigen::Map<const Eigen::VectorXd>(obs.data(), t.inputs()));
      },
      "obs"_a, "Pre-order index of the leaf the observation reaches; counts nothing.");

  cls.def(
      "add_node",
      [](Tree& t, std::uint64_t seed, const std::string& strategy) {
        Rng rng(seed);
        return to_int_array(t.add_node(rng, parse_growth_strategy(strategy)));
      },
      "seed"_a, "strategy"_a = "random", R"doc(
Grows the tree by two nodes without changing its policy and returns the growth
map: for every index of the new weight vector, the old index its value came
from, or -1 where it is new. `strategy` is "random" (the thesis' random walk)
or "most-activated" (the leaf reached most often).
)doc");
  cls.def(
      "add_node_at",
      [](Tree& t, int leaf, std::uint64_t seed) {
        Rng rng(seed);
        return to_int_array(t.add_node_at(leaf, rng));
      },
      "leaf"_a, "seed"_a = 0, "add_node at the leaf with this pre-order index; `seed` draws a new root split.");
  cls.def(
      "pick_random_leaf", [](const Tree& t, std::uint64_t seed) {
        Rng rng(seed);
        return t.pick_random_leaf(rng);
      },
      "seed"_a, "Pre-order index of the leaf add_node(seed) would grow at.");

  cls.def(
      "fold_input_scaling",
      [](const Tree& t, const WeightRows& weights, const std::vector<double>& shift, const std::vector<double>& scale) {
        return fold_rows(weights, [&](std::span<double> row) { t.fold_input_scaling(row, shift, scale); });
      },
      "weights"_a, "shift"_a, "scale"_a, R"doc(
Weight vectors (one, or one per row) for this structure whose functions read
the normalised observation (x - shift) * scale, rewritten for functions that
read x itself: the same policy up to rounding. Returns new arrays.
)doc");
  cls.def(
      "fold_leaf_outputs",
      [](const Tree& t, const WeightRows& weights, double scale, double offset) {
        return fold_rows(weights, [&](std::span<double> row) { t.fold_leaf_outputs(row, scale, offset); });
      },
      "weights"_a, "scale"_a, "offset"_a, R"doc(
Weight vectors (one, or one per row) rewritten so that every leaf outputs
scale * y + offset where it output y (linear and constant leaves only).
Returns new arrays.
)doc");
  cls.def(
      "weight_roles",
      [](const Tree& t) {
        const auto roles = t.weight_roles();
        py::array_t<std::int8_t> out(static_cast<py::ssize_t>(roles.size()));
        std::transform(roles.begin(), roles.end(), out.mutable_data(),
                       [](Tree::WeightRole role) { return static_cast<std::int8_t>(role); });
        return out;
      },
      R"doc(
One int8 per flat weight (get_weights' order): 0 where it multiplies an input
(an entry of a linear or perceptron W), 1 for such a function's bias, 2 for a
constant leaf's output.
)doc");
  cls.def(
      "axis_features",
      [](const Tree& t) {
        return to_int_array(t.axis_features());
      },
      R"doc(
One int per flat weight (get_weights' order): the feature an axis split tests
where the weight is that split's threshold, -1 for every other weight.
)doc");
  cls.def(
      "input_terms",
      [](const Tree& t) {
        const auto roles = t.weight_roles();
        py::array_t<bool> out(static_cast<py::ssize_t>(roles.size()));
        std::transform(roles.begin(), roles.end(), out.mutable_data(),
                       [](Tree::WeightRole role) { return role == Tree::WeightRole::input_term; });
        return out;
      },
      R"doc(
One bool per flat weight (get_weights' order): True where it multiplies an
input (weight_roles() == 0).
)doc");
  cls.def(
      "activation_counts",
      [](const Tree& t) { return to_int_array(t.activation_counts()); },
      "How often each node was activated, pre-order.");
  cls.def("reset_activation_counts", &Tree::reset_activation_counts);

  cls.def("to_dict", &Tree::to_spec, "The tree as the plain nested NODE description of the policy file.");
  cls.def_static(
      "from_dict", [](const Value& spec) { return std::make_shared<Tree>(Tree::from_spec(spec)); }, "spec"_a,
      "Builds a tree from to_dict() data; ValueError names the offending field.");
  cls.def(
      "rules",
      [](const Tree& t, std::optional<std::vector<std::string>> names, int precision, std::optional<ActionSpace> actions,
         std::optional<std::vector<std::string>> action_names) {
        return to_rules(t, render_options(std::move(names), precision, std::move(actions), std::move(action_names)));
      },
      "names"_a = py::none(), "precision"_a = 3, "actions"_a = py::none(), "action_names"_a = py::none(),
      "Nested if/else rules, one line per split or leaf; with a discrete action space `actions`, a\n"
      "constant leaf prints as the action it chooses (its name from `action_names`, else \"action k\").");
  cls.def(
      "to_dot",
      [](const Tree& t, std::optional<std::vector<std::string>> names, int precision, std::optional<ActionSpace> actions,
         std::optional<std::vector<std::string>> action_names) {
        return to_dot(t, render_options(std::move(names), precision, std::move(actions), std::move(action_names)));
      },
      "names"_a = py::none(), "precision"_a = 3, "actions"_a = py::none(), "action_names"_a = py::none(),
      "Graphviz DOT text; `actions` and `action_names` as for rules().");

  cls.def("copy", [](const Tree& t) { return std::make_shared<Tree>(t); }, "A deep copy.");
  cls.def("__copy__", [](const Tree& t) { return std::make_shared<Tree>(t); });
  cls.def("__deepcopy__", [](const Tree& t, py::dict) { return std::make_shared<Tree>(t); }, "memo"_a);
  // The split kind travels with the nodes: a single leaf's spec cannot say it.
  cls.def(py::pickle([](const Tree& t) { return py::make_tuple(t.to_spec(), std::string(to_string(t.split_kind()))); },
                     [](const py::tuple& state) {
                       auto tree = std::make_shared<Tree>(Tree::from_spec(state[0].cast<Value>()));
                       tree->set_split_kind(parse_function_kind(state[1].cast<std::string>()));
                       return tree;
                     }));
  cls.def("__repr__", [](const Tree& t) {
    return "Tree(inputs=" + std::to_string(t.inputs()) + ", outputs=" + std::to_string(t.outputs()) +
           ", nodes=" + std::to_string(t.num_nodes()) + ", weights=" + std::to_string(t.num_weights()) + ")";
  });
}

}  // namespace treevo::bindings
