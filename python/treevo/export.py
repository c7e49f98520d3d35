"""`treevo export`: a policy as source code that runs without treevo, a C99 header or a plain Python module.

The policy is read and validated by the core (`Policy.load`); this module only prints its tree. In double
precision the code computes what the core computes, operation for operation: a split goes left when its
value is >= 0 (NaN goes right), and w·x is summed in the order Eigen sums it in the core's build (x86-64,
SSE2: two lanes of pairs), so the actions are the same doubles as `Policy.act`'s and `treevo-eval`'s:

- a split's w·x (Eigen's redux), with p_i = w_i·x_i: lanes a = (p0, p1) and c = (p2, p3) each add the next
  pair, four terms at a time; then a += c, a last pair into a, a0 + a1, an odd last term, and + b. Under
  four terms it is p0 + p1 (+ p2), one term p0;
- a leaf's W x + b with more than one output (Eigen's row-major GEMV): per row, lanes from (0, 0) adding
  pairs, a0 + a1, an odd last term, then b + that; with one output it is b + the split's w·x.

With ``precision="float"`` every number is a float and the arithmetic float (docs/cli.md states the bound).
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__
from .policy import Policy

C_KEYWORDS = frozenset(
    "auto break case char const continue default do double else enum extern float for goto if inline int long "
    "register restrict return short signed sizeof static struct switch typedef union unsigned void volatile while "
    "_Bool _Complex _Imaginary".split())
IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def check_name(name: str) -> str:
    """`name` if it can prefix the header's identifiers; a ValueError naming --name otherwise."""
    if not IDENTIFIER.fullmatch(name) or name in C_KEYWORDS or name.startswith("__") or re.match(r"_[A-Z]", name):
        raise ValueError(f"name: expected a C identifier (letters, digits and _, not starting with a digit, not a "
                         f"keyword or a reserved name), got {name!r}")
    return name


@dataclass(frozen=True)
class Node:
    """One node of the tree in pre-order: its index, kind, the offset of its numbers (in `weights` for a linear
    or perceptron function, else in `literals`), feature (axis), output range, and for a split the index of
    its right child (the left is index + 1)."""
    index: int
    kind: str
    offset: int
    feature: int
    range: tuple[float, float] | None
    right: int | None


def flatten(spec: dict[str, Any]) -> tuple[list[Node], list[float], list[float]]:
    """The tree's nodes in pre-order, the weights of the linear and perceptron functions in one flat list
    (each node's W row by row, then b), and each node's axis threshold or constant outputs as `literals`."""
    nodes: list[Node] = []
    weights: list[float] = []
    literals: list[float] = []

    def visit(node: dict[str, Any]) -> None:
        kind, index = node["function"], len(nodes)
        offset = len(literals) if kind in ("axis", "constant") else len(weights)
        (literals if kind in ("axis", "constant") else weights).extend(float(w) for w in node["weights"])
        nodes.append(None)  # type: ignore[arg-type]  # placeholder: the right child's index is known after the left
        bounds = tuple(float(b) for b in node["range"]) if "range" in node else None
        right = None
        if "left" in node:
            visit(node["left"])
            right = len(nodes)
            visit(node["right"])
        nodes[index] = Node(index, kind, offset, int(node.get("feature", 0)), bounds, right)  # type: ignore[arg-type]

    visit(spec)
    return nodes, weights, literals


def _float_literal(value: float, precision: str) -> str:
    if precision == "double":
        return repr(value)
    with np.errstate(over="ignore"):
        f32 = np.float32(value)
    if not np.isfinite(f32):
        raise ValueError(f"precision: {value!r} in the policy is beyond a float's range; export it in double")
    text = str(f32)
    return (text if any(c in text for c in ".e") else text + ".0") + "f"


def _comment_text(text: str) -> str:
    """Text safe inside a C block comment (no comment end, no trigraph)."""
    return text.replace("*/", "* /").replace("??", "? ?")


def policy_hash(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


# -- C ------------------------------------------------------------------------------------------------------

def _c_dot(n: int, t: str) -> list[str]:
    """The body of dot(w, x): Eigen's sum order (module docstring) unrolled for n inputs."""
    p = lambda i: f"w[{i}] * x[{i}]"  # noqa: E731
    if n < 4:
        return [f"    return {' + '.join(p(i) for i in range(n))};"]
    pairs, quads = n // 2 * 2, n // 4 * 4
    body = [f"    {t} a0 = {p(0)}, a1 = {p(1)}, b0 = {p(2)}, b1 = {p(3)}, s;"]
    if quads > 4:
        body += ["    int i;",
                 f"    for (i = 4; i < {quads}; i += 4) {{",
                 "        a0 += w[i] * x[i];", "        a1 += w[i + 1] * x[i + 1];",
                 "        b0 += w[i + 2] * x[i + 2];", "        b1 += w[i + 3] * x[i + 3];", "    }"]
    body += ["    a0 += b0;", "    a1 += b1;"]
    if pairs > quads:
        body += [f"    a0 += {p(quads)};", f"    a1 += {p(quads + 1)};"]
    body += ["    s = a0 + a1;"]
    if n % 2:
        body += [f"    s += {p(n - 1)};"]
    return body + ["    return s;"]


def _c_affine(n: int, k: int, t: str, zero: str) -> list[str]:
    """The body of affine(w, x, y) for k >= 2 outputs: Eigen's row-major GEMV order (module docstring)."""
    body = ["    int r, j;", f"    for (r = 0; r < {k}; ++r) {{", f"        const {t} *row = w + r * {n};",
            f"        {t} a0 = {zero}, a1 = {zero}, s;",
            f"        for (j = 0; j + 1 < {n}; j += 2) {{", "            a0 += row[j] * x[j];",
            "            a1 += row[j + 1] * x[j + 1];", "        }", "        s = a0 + a1;"]
    if n % 2:
        body += [f"        s += row[{n - 1}] * x[{n - 1}];"]
    return body + [f"        y[r] = w[{k * n} + r] + s;", "    }"]


def c_header(policy: Policy, *, name: str = "treevo_policy", precision: str = "double",
             comment: str = "") -> str:
    """The policy as one C99 header defining NAME_act; `comment` (the source, its rules) heads it."""
    check_name(name)
    if precision not in ("double", "float"):
        raise ValueError(f"precision: expected 'double' or 'float', got {precision!r}")
    t, exp = ("double", "exp") if precision == "double" else ("float", "expf")
    lit = lambda v: _float_literal(v, precision)  # noqa: E731
    zero, one = lit(0.0), lit(1.0)
    spec = policy.to_dict()
    nodes, weights, literals = flatten(spec["tree"])
    n, space = spec["observation_dim"], policy.action_space
    k = space.tree_outputs
    discrete = space.type == "discrete"
    upper = name.upper()
    kinds = {node.kind for node in nodes}
    computed_leaf = any(node.right is None and node.kind != "constant" for node in nodes)
    one_output_dot, leaf_affine = computed_leaf and k == 1, computed_leaf and k > 1
    split_dot = any(node.right is not None and node.kind == "linear" for node in nodes)

    out = [f"/* {line}".rstrip() if i == 0 else f" * {line}".rstrip()
           for i, line in enumerate(_comment_text(comment).splitlines() or [""])]
    what = (f"action[0] = the chosen action ({space.start} to {space.start + space.n - 1})" if discrete
            else f"action[0..{k - 1}] = the box action")
    out += [" *", f" * void {name}_act(const {t} *observation, {t} *action): observation[0..{n - 1}] in, {what}.",
            " * Include this file in one C file of your program; it needs <math.h> at most, allocates nothing and",
            " * changes no global. For the doubles Policy.act gives, compile it without contracting a * b + c into",
            " * a fused multiply-add, as the core is built (-std=c99 does not contract; else -ffp-contract=off).",
            " */",
            f"#ifndef {upper}_H", f"#define {upper}_H", ""]
    if "perceptron" in kinds:
        out += ["#include <math.h>", ""]
    out += [f"#define {upper}_OBSERVATION_DIM {n}",
            f"#define {upper}_ACTION_DIM {1 if discrete else k}", ""]
    if weights:
        out += [f"static const {t} {name}_w[{len(weights)}] = {{"]
        out += ["    " + ", ".join(lit(w) for w in weights[i:i + 6]) + "," for i in range(0, len(weights), 6)]
        out[-1] = out[-1].rstrip(",")
        out += ["};", ""]
    if split_dot or one_output_dot:
        out += [f"static {t} {name}_dot(const {t} *w, const {t} *x) {{", *_c_dot(n, t), "}", ""]
    if leaf_affine:
        out += [f"static void {name}_affine(const {t} *w, const {t} *x, {t} *y) {{",
                *_c_affine(n, k, t, zero), "}", ""]
    out += [f"void {name}_act(const {t} *observation, {t} *action);", "",
            f"void {name}_act(const {t} *observation, {t} *action) {{",
            f"    const {t} *x = observation;" if kinds != {"constant"} else "    (void)observation;  /* constant */",
            f"    {t} y[{k}];"]
    if any(node.range is not None for node in nodes if node.right is not None):
        out += [f"    {t} v;"]
    out += ["    int k;"]
    if discrete:
        out += ["    int best = 0;"]
    else:
        out += [f"    static const {t} low[{k}] = {{{', '.join(lit(v) for v in space.low)}}};",
                f"    static const {t} span[{k}] = {{{', '.join(lit(h - lo) for lo, h in zip(space.low, space.high))}}};"]

    def clamp(target: str, bounds: tuple[float, float], indent: str) -> list[str]:
        low, high = lit(bounds[0]), lit(bounds[1])
        return [f"{indent}{target} = {target} < {low} ? {low} : {target};",
                f"{indent}{target} = {high} < {target} ? {high} : {target};"]

    leaves = [node for node in nodes if node.right is None]
    targets = {node.right for node in nodes}
    for node in nodes:
        if node.index in targets:
            out += [f"node{node.index}:"]
        if node.right is not None:  # a split: left (the next node) when its value is >= 0, NaN right
            value = (f"x[{node.feature}] - {lit(literals[node.offset])}" if node.kind == "axis"
                     else f"{name}_dot({name}_w + {node.offset}, x) + {name}_w[{node.offset + n}]")
            if node.range is None:
                out += [f"    if (!({value} >= {zero})) goto node{node.right};"]
            else:
                out += [f"    v = {value};", *clamp("v", node.range, "    "),
                        f"    if (!(v >= {zero})) goto node{node.right};"]
            continue
        if node.kind == "constant":
            out += [f"    y[{o}] = {lit(literals[node.offset + o])};" for o in range(k)]
        elif k == 1:
            out += [f"    y[0] = {name}_w[{node.offset + n}] + {name}_dot({name}_w + {node.offset}, x);"]
        else:
            out += [f"    {name}_affine({name}_w + {node.offset}, x, y);"]
        if node.kind == "perceptron":
            out += [f"    for (k = 0; k < {k}; ++k) y[k] = {one} / ({one} + {exp}(-y[k]));"]
        if node.range is not None:
            out += [f"    for (k = 0; k < {k}; ++k) {{", *clamp("y[k]", node.range, "        "), "    }"]
        if node is not leaves[-1]:
            out += ["    goto decode;"]
    if len(leaves) > 1:
        out += ["decode:"]
    if discrete:
        start = f"{space.start}LL + " if space.start else ""
        out += [f"    for (k = 1; k < {k}; ++k)", "        if (y[k] > y[best]) best = k;",
                f"    action[0] = ({t})({start}best);"]
    else:
        out += [f"    for (k = 0; k < {k}; ++k) {{",
                f"        {t} unit = y[k] < {zero} ? {zero} : ({one} < y[k] ? {one} : y[k]);",
                "        action[k] = low[k] + unit * span[k];", "    }"]
    out += ["}", "", f"#endif /* {upper}_H */", ""]
    return "\n".join(out)


# -- Python -------------------------------------------------------------------------------------------------

_PY_RUNTIME = '''
def _dot(w, o, x):
    """w[o:o+n]·x in the core's (Eigen's) order: two lanes of pairs, four at a time, then the odd term."""
    n = OBSERVATION_DIM
    if n < 2:
        return w[o] * x[0]
    a0, a1 = w[o] * x[0], w[o + 1] * x[1]
    i = 2
    if n >= 4:
        b0, b1 = w[o + 2] * x[2], w[o + 3] * x[3]
        i = 4
        while i + 4 <= n:
            a0 += w[o + i] * x[i]
            a1 += w[o + i + 1] * x[i + 1]
            b0 += w[o + i + 2] * x[i + 2]
            b1 += w[o + i + 3] * x[i + 3]
            i += 4
        a0 += b0
        a1 += b1
        if i + 2 <= n:
            a0 += w[o + i] * x[i]
            a1 += w[o + i + 1] * x[i + 1]
            i += 2
    s = a0 + a1
    if i < n:
        s += w[o + i] * x[i]
    return s


def _affine(w, o, x):
    """W x + b for a leaf at w[o:], in the core's (Eigen's GEMV) order: per row, lanes of pairs from 0."""
    n, k = OBSERVATION_DIM, _OUTPUTS
    if k == 1:
        return [w[o + n] + _dot(w, o, x)]
    y = []
    for r in range(k):
        row = o + r * n
        a0 = a1 = 0.0
        j = 0
        while j + 1 < n:
            a0 += w[row + j] * x[j]
            a1 += w[row + j + 1] * x[j + 1]
            j += 2
        s = a0 + a1
        if n % 2:
            s += w[row + n - 1] * x[n - 1]
        y.append(w[o + k * n + r] + s)
    return y


def _logistic(v):
    try:
        return 1.0 / (1.0 + math.exp(-v))
    except OverflowError:  # C's exp gives inf there, and 1 / (1 + inf) is 0
        return 0.0


def _clamp(v, bounds):
    if bounds is None:
        return v
    low, high = bounds
    v = low if v < low else v
    return high if high < v else v


def act(observation):
    """The action for one observation: an int (discrete) or a float64 array (box), as Policy.act gives."""
    x = np.asarray(observation, dtype=np.float64).reshape(-1).tolist()
    if len(x) != OBSERVATION_DIM:
        raise ValueError(f"observation: expected {OBSERVATION_DIM} values, got {len(x)}")
    for i, v in enumerate(x):
        if not math.isfinite(v):
            raise ValueError(f"observation[{i}] is {v}: a policy acts on finite observations only")
    i = 0
    while True:
        kind, at, feature, bounds, right = _NODES[i]
        if right is None:
            break
        v = x[feature] - _LITERALS[at] if kind == "axis" else _dot(_WEIGHTS, at, x) + _WEIGHTS[at + OBSERVATION_DIM]
        i = i + 1 if _clamp(v, bounds) >= 0.0 else right
    if kind == "constant":
        y = list(_LITERALS[at:at + _OUTPUTS])
    else:
        y = _affine(_WEIGHTS, at, x)
        if kind == "perceptron":
            y = [_logistic(v) for v in y]
    y = [_clamp(v, bounds) for v in y]
    if _START is not None:
        best = 0
        for k in range(1, _OUTPUTS):
            if y[k] > y[best]:
                best = k
        return _START + best
    return np.array([low + (0.0 if v < 0.0 else (1.0 if 1.0 < v else v)) * span
                     for v, low, span in zip(y, _LOW, _SPAN)], dtype=np.float64)
'''


def python_module(policy: Policy, *, comment: str = "") -> str:
    """The policy as one Python module (numpy and the standard library) defining act(observation)."""
    spec = policy.to_dict()
    nodes, weights, literals = flatten(spec["tree"])
    space = spec["action_space"]
    discrete = space["type"] == "discrete"
    doc = comment.replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
    table = [(node.kind, node.offset, node.feature, node.range, node.right) for node in nodes]
    out = [f'"""{doc}'.rstrip(), "",
           "act(observation) gives the action as treevo's Policy.act does, the same numbers; it needs numpy only.",
           '"""', "", "import math", "", "import numpy as np", "",
           f"OBSERVATION_DIM = {spec['observation_dim']}",
           f"ACTION_DIM = {1 if discrete else len(space['low'])}",
           f"_OUTPUTS = {policy.action_space.tree_outputs}",
           f"_START = {int(space.get('start', 0)) if discrete else None}",
           f"_LOW = {tuple(float(v) for v in space['low'])!r}" if not discrete else "_LOW = ()",
           f"_SPAN = {tuple(float(h) - float(lo) for lo, h in zip(space['low'], space['high']))!r}"
           if not discrete else "_SPAN = ()",
           "# W row by row then b, for each linear and perceptron node in pre-order",
           f"_WEIGHTS = {tuple(weights)!r}",
           "# each axis split's threshold and each constant leaf's outputs, in pre-order",
           f"_LITERALS = {tuple(literals)!r}",
           "# (function, offset, feature, range, right child or None for a leaf); the left child is the next node",
           "_NODES = (", *[f"    {row!r}," for row in table], ")", _PY_RUNTIME]
    return "\n".join(out)


def export(policy: Policy, to: str, *, name: str = "treevo_policy", precision: str = "double",
           comment: str = "") -> str:
    """The source `treevo export` writes: `to` is "c" or "python"."""
    if to == "c":
        return c_header(policy, name=name, precision=precision, comment=comment)
    if to == "python":
        if precision != "double":
            raise ValueError("precision: a Python module computes in double (Python's float); float is for C")
        return python_module(policy, comment=comment)
    raise ValueError(f"to: expected 'c' or 'python', got {to!r}")


def header_comment(path: str | Path, policy: Policy, rules: str) -> str:
    """What heads an exported file: where it came from (the file's sha256), the env, and `rules`."""
    return (f"Exported by treevo {__version__} from {Path(path).name} (sha256 {policy_hash(path)})\n"
            f"env: {policy.env_id or 'none named'}\n\n{rules}")


__all__ = ["check_name", "c_header", "python_module", "export", "header_comment", "flatten", "Node"]
