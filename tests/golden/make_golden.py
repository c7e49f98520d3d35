"""Writes the golden files that keep the Python and C++ policy readers honest.

For each case NAME, three files next to this script:

  NAME.policy.json   a policy file written by Python's Policy.save
  NAME.obs.txt       observations, one per line, in the formats treevo-eval's
                     --stdin accepts (spaces, commas, tabs, scientific notation...)
  NAME.actions.txt   Policy.act's action for each line: an integer, or the
                     space-separated repr of each float

tests/python/test_treevo_eval.py checks that Policy.load and treevo-eval both
reproduce NAME.actions.txt exactly. The output is committed; run this script
again (PYTHONPATH=python python tests/golden/make_golden.py) only when the
policy-file format or the action decoding changes on purpose, and say so in
the commit.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from treevo import ActionSpace, Policy, Tree

HERE = Path(__file__).resolve().parent
LINES = 300


@dataclass
class Case:
    name: str
    policy: Policy
    observations: list[str]


def grown_tree(inputs: int, outputs: int, leaf: str, nodes: int, seed: int) -> Tree:
    """Random growth to `nodes` nodes, then fresh weights in [-2, 2] so that the
    copies growth made differ and every leaf can be reached."""
    rng = np.random.default_rng(seed)
    tree = Tree(inputs, outputs, leaf=leaf, seed=int(rng.integers(2**32)))
    while tree.num_nodes < nodes:
        tree.add_node(int(rng.integers(2**32)))
    tree.set_weights(rng.uniform(-2.0, 2.0, tree.num_weights))
    return tree


def with_flags(tree: Tree, fixed: list[int], ranges: dict[int, list[float]], counts_seed: int) -> Tree:
    """The tree with the nodes at these pre-order indices fixed (not learnable),
    output ranges on others, and activation counts, as a trained file has them."""
    spec = tree.to_dict()
    nodes = []

    def walk(node: dict) -> None:
        nodes.append(node)
        for child in ("left", "right"):
            if child in node:
                walk(node[child])

    walk(spec)
    rng = np.random.default_rng(counts_seed)
    for node in nodes:
        node["activations"] = int(rng.integers(0, 10**9))
    for i in fixed:
        nodes[i]["learnable"] = False
    for i, bounds in ranges.items():
        nodes[i]["range"] = bounds
    return Tree.from_dict(spec)


def number_text(x: float, rng: np.random.Generator) -> str:
    kind = rng.uniform()
    if kind < 0.1:
        return f"{x:.17e}"  # scientific notation, still exact
    if kind < 0.15 and x > 0:
        return f"+{x!r}"
    return repr(x)


def observation_lines(rng: np.random.Generator, inputs: int, lines: int = LINES) -> list[str]:
    separators = [" ", ",", ", ", "\t", " , ", "  "]
    out = []
    for _ in range(lines):
        values = []
        for _ in range(inputs):
            kind = rng.uniform()
            if kind < 0.04:
                values.append(0.0)
            elif kind < 0.07:
                values.append(-0.0)
            elif kind < 0.10:
                values.append(float(rng.uniform(-1e3, 1e3)))
            elif kind < 0.12:
                values.append(float(rng.uniform(-1, 1) * 1e-300))
            else:
                values.append(float(rng.uniform(-3.0, 3.0)))
        line = separators[int(rng.integers(len(separators)))].join(number_text(x, rng) for x in values)
        if rng.uniform() < 0.1:
            line = f"  {line}  "
        out.append(line)
    return out


def boundary_lines() -> list[str]:
    """Observations on the split's boundary: exactly 0 goes left, whatever its sign."""
    xs = [0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, 1.0, -1.0]
    return [f"{a!r} {b!r}" for a in xs for b in xs]


def cases() -> list[Case]:
    rng = np.random.default_rng(20240604)
    box_wide = ActionSpace.box([-1.0, 0.0, -0.5], [1.0, 10.0, 0.25])
    boundary = Tree.from_dict({
        "function": "linear", "inputs": 2, "outputs": 1, "weights": [1.0, 0.0, 0.0],
        "left": {"function": "constant", "inputs": 2, "outputs": 2, "weights": [0.0, 1.0]},
        "right": {"function": "constant", "inputs": 2, "outputs": 2, "weights": [1.0, 0.0]},
    })
    return [
        Case("cartpole_grown",
             Policy(grown_tree(4, 2, "perceptron", 9, 1), ActionSpace.discrete(2), env_id="treevo/CartPole-v1"),
             observation_lines(rng, 4)),
        Case("acrobot_flags",
             Policy(with_flags(grown_tree(6, 3, "linear", 7, 2), fixed=[1, 4], ranges={3: [-0.5, 0.5]},
                               counts_seed=3),
                    ActionSpace.discrete(3), env_id="treevo/Acrobot-v1"),
             observation_lines(rng, 6)),
        Case("discrete_start",
             Policy(grown_tree(3, 4, "constant", 5, 4), ActionSpace.discrete(4, start=-2)),
             observation_lines(rng, 3)),
        Case("pendulum_box",
             Policy(grown_tree(3, 1, "perceptron", 7, 5), ActionSpace.box([-2.0], [2.0]), env_id="treevo/Pendulum-v1"),
             observation_lines(rng, 3)),
        Case("mountain_car_continuous",
             Policy(grown_tree(2, 1, "perceptron", 5, 6), ActionSpace.box([-1.0], [1.0]),
                    env_id="treevo/MountainCarContinuous-v0"),
             observation_lines(rng, 2)),
        Case("box_wide_linear",
             Policy(with_flags(grown_tree(5, 3, "linear", 11, 7), fixed=[0], ranges={2: [0.1, 0.9]}, counts_seed=8),
                    box_wide),
             observation_lines(rng, 5)),
        Case("single_leaf", Policy(grown_tree(2, 2, "perceptron", 1, 9), ActionSpace.box([0.0, -3.0], [1.0, 3.0])),
             observation_lines(rng, 2, lines=50)),
        Case("boundary", Policy(boundary, ActionSpace.discrete(2)), boundary_lines()),
    ]


def action_text(action: object) -> str:
    if isinstance(action, int):
        return str(action)
    return " ".join(repr(float(a)) for a in np.asarray(action))


def parse(line: str) -> np.ndarray:
    return np.array([float(t) for t in line.replace(",", " ").split()])


def main() -> None:
    for case in cases():
        case.policy.save(HERE / f"{case.name}.policy.json")
        # Actions of the policy as read back from its file, as a user would load it.
        policy = Policy.load(HERE / f"{case.name}.policy.json")
        actions = [action_text(policy.act(parse(line))) for line in case.observations]
        (HERE / f"{case.name}.obs.txt").write_text("\n".join(case.observations) + "\n")
        (HERE / f"{case.name}.actions.txt").write_text("\n".join(actions) + "\n")
        print(f"{case.name}: {len(actions)} observations")


if __name__ == "__main__":
    main()
