#include "treevo/render.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace treevo {

namespace {

std::string input_name(const RenderOptions& options, int i) {
  if (i < static_cast<int>(options.input_names.size()) && !options.input_names[i].empty())
    return options.input_names[i];
  std::string name = "x";  // appended, not "x" + ...: GCC 12 warns falsely (-Wrestrict) on that form
  name += std::to_string(i);
  return name;
}

std::string number(double x, int precision) {
  std::ostringstream out;
  out << std::setprecision(precision) << x;
  return out.str();
}

// "0.31*x0 - 1.2*x3 + 0.1" for one row of W and its bias.
std::string affine(const double* row, double bias, int inputs, const RenderOptions& options) {
  std::string out;
  for (int i = 0; i < inputs; ++i) {
    if (row[i] == 0.0) continue;
    // A coefficient of 1 is left out: "x0", not "1*x0".
    const std::string coefficient = std::abs(row[i]) == 1.0 ? "" : number(std::abs(row[i]), options.precision) + "*";
    const std::string magnitude = coefficient + input_name(options, i);
    if (out.empty()) out = (row[i] < 0 ? "-" : "") + magnitude;
    else out += (row[i] < 0 ? " - " : " + ") + magnitude;
  }
  if (out.empty()) return number(bias, options.precision);
  if (bias != 0.0) out += (bias < 0 ? " - " : " + ") + number(std::abs(bias), options.precision);
  return out;
}

// One expression per output.
std::vector<std::string> leaf_outputs(const Function& fn, const RenderOptions& options) {
  const auto w = fn.weights();
  std::vector<std::string> out;
  for (int o = 0; o < fn.outputs(); ++o) {
    if (fn.kind() == FunctionKind::constant) {
      out.push_back(number(w[o], options.precision));
    } else {
      const std::string z = affine(w.data() + o * fn.inputs(), w[fn.outputs() * fn.inputs() + o], fn.inputs(), options);
      out.push_back(fn.kind() == FunctionKind::perceptron ? "logistic(" + z + ")" : z);
    }
  }
  return out;
}

// The action a constant leaf always chooses, when the options' action space is discrete.
std::optional<std::string> fixed_action(const Function& fn, const RenderOptions& options) {
  if (fn.kind() != FunctionKind::constant || !options.actions || !options.actions->is_discrete()) return std::nullopt;
  const auto w = fn.weights();
  const std::int64_t action = options.actions->decode_discrete(Eigen::Map<const Eigen::VectorXd>(w.data(), fn.outputs()));
  const auto index = static_cast<std::size_t>(action - options.actions->start());
  if (index < options.action_names.size() && !options.action_names[index].empty()) return options.action_names[index];
  return "action " + std::to_string(action);
}

// Constants and single outputs on one line; several affine outputs one per line,
// each indented by `pad` + 4 (a leaf of 4 perceptrons on 24 inputs is unreadable in one line).
std::string leaf_expression(const Function& fn, const RenderOptions& options, const std::string& pad = "",
                            bool multiline = false) {
  if (const auto action = fixed_action(fn, options)) return *action;
  const auto outputs = leaf_outputs(fn, options);
  const bool split_lines = multiline && fn.kind() != FunctionKind::constant && outputs.size() > 1;
  std::string out = "[";
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    if (split_lines) out += "\n" + pad + "    " + outputs[o] + ",";
    else out += (o > 0 ? ", " : "") + outputs[o];
  }
  out += split_lines ? "\n" + pad + "]" : "]";
  if (fn.range())
    out = "clip(" + out + ", " + number(fn.range()->low, options.precision) + ", " +
          number(fn.range()->high, options.precision) + ")";
  return out;
}

// "x3 >= 0.5" for an axis split, "0.31*x0 - 1.2*x3 + 0.1 >= 0" for a linear one.
std::string split_condition(const Function& fn, const RenderOptions& options) {
  const auto w = fn.weights();
  if (fn.kind() == FunctionKind::axis) return input_name(options, fn.feature()) + " >= " + number(w[0], options.precision);
  return affine(w.data(), w[fn.inputs()], fn.inputs(), options) + " >= 0";
}

void rules(const Node& node, int indent, const RenderOptions& options, std::ostringstream& out) {
  const std::string pad(static_cast<std::size_t>(4 * indent), ' ');
  if (node.is_leaf()) {
    out << pad << "return " << leaf_expression(node.fn, options, pad, true) << '\n';
    return;
  }
  out << pad << "if " << split_condition(node.fn, options) << ":\n";
  rules(*node.left, indent + 1, options, out);
  out << pad << "else:\n";
  rules(*node.right, indent + 1, options, out);
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

// `steps`: the root's activations, one per step acted on; 0 before any.
int dot(const Node& node, std::uint64_t steps, int& next_id, const RenderOptions& options, std::ostringstream& out) {
  const int id = next_id++;
  const std::string share =
      steps == 0 ? std::string()
                 : number(100.0 * static_cast<double>(node.fn.activations()) / static_cast<double>(steps), 3) +
                       " % of steps (" + std::to_string(node.fn.activations()) + ")";
  if (node.is_leaf()) {
    // Several affine outputs one per line, as the rules print them, left-justified: in DOT "\l"
    // ends a line flush left (and "\n" one centred), so the share after it needs no separator.
    std::string label;
    bool multiline = false;
    for (char c : escape(leaf_expression(node.fn, options, "", true))) {
      if (c == '\n') multiline = true;
      label += c == '\n' ? std::string("\\l") : std::string(1, c);
    }
    if (multiline) label += "\\l" + share;
    else if (!share.empty()) label += "\\n" + share;
    out << "  n" << id << " [shape=box, label=\"" << label << "\"];\n";
    return id;
  }
  out << "  n" << id << " [shape=ellipse, label=\"" << escape(split_condition(node.fn, options))
      << (share.empty() ? "" : "\\n" + share) << "\"];\n";
  const int left = dot(*node.left, steps, next_id, options, out);
  const int right = dot(*node.right, steps, next_id, options, out);
  out << "  n" << id << " -> n" << left << " [label=\"yes\"];\n";
  out << "  n" << id << " -> n" << right << " [label=\"no\"];\n";
  return id;
}

}  // namespace

std::string to_rules(const Tree& tree, const RenderOptions& options) {
  std::ostringstream out;
  rules(tree.root(), 0, options, out);
  return out.str();
}

std::string to_dot(const Tree& tree, const RenderOptions& options) {
  std::ostringstream out;
  out << "digraph tree {\n";
  int next_id = 0;
  dot(tree.root(), tree.root().fn.activations(), next_id, options, out);
  out << "}\n";
  return out.str();
}

}  // namespace treevo
