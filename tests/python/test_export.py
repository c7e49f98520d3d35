"""treevo export: the C header (compiled with cc -std=c99 -Wall -Wextra -Werror -pedantic) and the Python module
give the very doubles Policy.act and treevo-eval give, on every committed policy and on random trees of every
leaf and split kind with observations on their splits' boundaries; --float stays within its stated bound; bad
input is refused. One compile per batch of policies, so the file runs in seconds."""

from __future__ import annotations

import hashlib
import importlib.util
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from treevo import Policy, _core
from treevo.cli import main
from treevo.export import c_header, check_name, export, python_module

REPO = Path(__file__).resolve().parents[2]
CC = shutil.which("cc")
needs_cc = pytest.mark.skipif(CC is None, reason="no C compiler (cc) on PATH")
U = 2.0**-24  # a float's unit roundoff
TINY = 2.0**-100  # absolute, for numbers below a float's normal range (2^-126), which round to 0 or subnormals


def committed_policies() -> list[Path]:
    found = {p for top in ("results", "tests/golden") for p in (REPO / top).rglob("*.json")
             if b'"treevo-policy"' in p.read_bytes()[:200]}
    for config in (REPO / "configs").glob("*.toml"):
        init = tomllib.loads(config.read_text()).get("tree", {}).get("init")
        if init:
            found.add(REPO / init)
    return sorted(found)


def outputs_of(policy) -> int:
    return 1 if policy.action_space.type == "discrete" else policy.action_space.tree_outputs


def run_c(headers: list[tuple[str, object, str]], batches: list[np.ndarray], tmp: Path) -> list[np.ndarray]:
    """Compiles one driver over every (name, policy, precision) header and returns each policy's actions
    (rows of doubles) on its batch of observations."""
    lines = ["#include <stdio.h>"]
    table = []
    for i, (name, policy, precision) in enumerate(headers):
        (tmp / f"{name}.h").write_text(c_header(policy, name=name, precision=precision))
        lines.append(f'#include "{name}.h"')
        n, k = policy.observation_dim, outputs_of(policy)
        # One signature for the table: a float header is wrapped, observations and actions converted.
        lines += [f"static void run{i}(const double *x, double *a) {{",
                  f"    {precision} xs[{n}], as[{k}]; int j;",
                  f"    for (j = 0; j < {n}; ++j) xs[j] = ({precision})x[j];",
                  f"    {name}_act(xs, as);",
                  f"    for (j = 0; j < {k}; ++j) a[j] = (double)as[j];", "}"]
        table.append(f"{{run{i}, {name.upper()}_OBSERVATION_DIM, {name.upper()}_ACTION_DIM}}")
    lines += ["static const struct { void (*act)(const double *, double *); int n, k; } policies[] = {",
              "    " + ",\n    ".join(table), "};",
              "int main(void) {", "    int which, j; double x[65536], a[65536];",
              "    while (scanf(\"%d\", &which) == 1) {",
              "        for (j = 0; j < policies[which].n; ++j) if (scanf(\"%lf\", &x[j]) != 1) return 1;",
              "        policies[which].act(x, a);",
              "        for (j = 0; j < policies[which].k; ++j) printf(\"%a \", a[j]);",
              "        printf(\"\\n\");", "    }", "    return 0;", "}", ""]
    (tmp / "driver.c").write_text("\n".join(lines))
    built = subprocess.run([CC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-o",
                            str(tmp / "driver"), str(tmp / "driver.c"), "-lm"], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    stdin = "".join(f"{i} " + " ".join(repr(float(v)) for v in row) + "\n"
                    for i, batch in enumerate(batches) for row in batch)
    out = subprocess.run([str(tmp / "driver")], input=stdin, capture_output=True, text=True, check=True).stdout
    rows = [[float.fromhex(t) for t in line.split()] for line in out.splitlines()]
    results, at = [], 0
    for batch in batches:
        results.append(np.array(rows[at:at + len(batch)]))
        at += len(batch)
    return results


def run_python(policy, tmp: Path, name: str):
    path = tmp / f"{name}.py"
    path.write_text(python_module(policy))
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def as_row(action) -> list[float]:
    return [float(action)] if np.ndim(action) == 0 else [float(a) for a in action]


def eval_actions(evaluator: Path, path: Path, batch: np.ndarray) -> list[list[float]]:
    stdin = "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in batch)
    out = subprocess.run([str(evaluator), str(path), "--stdin"], input=stdin, capture_output=True, text=True,
                         check=True, timeout=60).stdout
    return [[float(t) for t in line.split()] for line in out.splitlines()]


def observations(policy, rng: np.random.Generator, rows: int = 300) -> np.ndarray:
    """Spread over scales, plus every axis split's threshold and linear split's zero (on the boundary)."""
    n = policy.observation_dim
    batch = rng.standard_normal((rows, n)) * rng.choice([1e-3, 0.1, 1.0, 10.0, 1e4], size=(rows, 1))
    boundary = []
    for node in nodes(policy.to_dict()["tree"]):
        if node["function"] == "axis":
            row = rng.standard_normal(n)
            row[node["feature"]] = node["weights"][0]
            boundary.append(row)
    return np.vstack([batch, *boundary]) if boundary else batch


def nodes(spec):
    yield spec
    if "left" in spec:
        yield from nodes(spec["left"])
        yield from nodes(spec["right"])


def check_same_actions(cases: list[tuple[Path | None, object, np.ndarray]], tmp: Path, evaluator,
                       c: list[np.ndarray] | None = None) -> None:
    """C (`c`, else compiled here), the Python module, Policy.act and (for files) treevo-eval: the same doubles
    on every observation."""
    if c is None:
        c = run_c([(f"p{i}", policy, "double") for i, (_, policy, _) in enumerate(cases)], [b for *_, b in cases],
                  tmp)
    for i, (path, policy, batch) in enumerate(cases):
        expected = [as_row(policy.act(row)) for row in batch]
        module = run_python(policy, tmp, f"m{i}")
        assert c[i].tolist() == expected, f"C against Policy.act: {path or policy.to_dict()}"
        assert [as_row(module.act(row)) for row in batch] == expected, f"Python against Policy.act: {path}"
        if evaluator is not None and path is not None:
            assert eval_actions(evaluator, path, batch) == expected, f"treevo-eval against Policy.act: {path}"


# -- committed policies ------------------------------------------------------------------------------------

def test_every_committed_policy_is_found():
    found = committed_policies()
    assert REPO / "results/lunar_lander/axis_distilled/distilled.json" in found  # a config's tree.init
    assert any("bipedal_walker" in str(p) for p in found) and len(found) >= 20


@pytest.fixture(scope="module")
def committed(tmp_path_factory):
    """Every committed policy on observations spread over scales, then the same rounded to float, and the C
    actions of its double header (on all) and its float header (on the rounded half): one compile."""
    if CC is None:
        pytest.skip("no C compiler (cc) on PATH")
    rng = np.random.default_rng(0)
    cases = []
    for path in committed_policies():
        policy = Policy.load(path)
        batch = observations(policy, rng, rows=150)
        cases.append((path, policy, np.vstack([batch, batch.astype(np.float32).astype(np.float64)])))
    headers = [(f"d{i}", p, "double") for i, (_, p, _) in enumerate(cases)]
    headers += [(f"f{i}", p, "float") for i, (_, p, _) in enumerate(cases)]
    batches = [b for *_, b in cases]
    results = run_c(headers, batches + [b[len(b) // 2:] for b in batches], tmp_path_factory.mktemp("committed"))
    return cases, results[:len(cases)], results[len(cases):]


def test_committed_policies_act_the_same_in_c_python_and_treevo_eval(committed, tmp_path, treevo_eval):
    cases, double, _ = committed
    check_same_actions(cases, tmp_path, treevo_eval, double)


# -- random trees of every kind ----------------------------------------------------------------------------

@st.composite
def policies(draw):
    """A random tree: every leaf kind (constant, linear, perceptron), split kind (linear, axis), ranges,
    1 to 13 inputs (every remainder of Eigen's pairs and fours), discrete (with a start) or box."""
    n = draw(st.integers(1, 13))
    k = draw(st.integers(1, 5))
    leaf = draw(st.sampled_from(["constant", "linear", "perceptron"]))
    split = draw(st.sampled_from(["linear", "axis"]))
    integral = draw(st.booleans())  # small integer weights: sums with exact zeros, ties between outputs
    weight = st.integers(-3, 3).map(float) if integral else st.floats(-5, 5, allow_subnormal=False)
    ranged = st.one_of(st.none(), st.tuples(st.floats(-2, 0.5), st.floats(0, 2)).map(sorted))

    def node(depth: int) -> dict:
        is_split = depth < 3 and draw(st.booleans())
        kind = split if is_split else leaf
        outputs = 1 if is_split else k
        count = 1 if kind == "axis" else outputs if kind == "constant" else outputs * (n + 1)
        spec = {"function": kind, "inputs": n, "outputs": outputs,
                "weights": draw(st.lists(weight, min_size=count, max_size=count))}
        if kind == "axis":
            spec["feature"] = draw(st.integers(0, n - 1))
        bounds = draw(ranged)
        if bounds is not None:
            spec["range"] = list(bounds)
        if is_split:
            spec["left"], spec["right"] = node(depth + 1), node(depth + 1)
        return spec

    tree = node(0)
    if draw(st.booleans()):
        space = {"type": "discrete", "n": k, "start": draw(st.integers(-3, 3))}
    else:
        low = draw(st.lists(st.floats(-10, 10), min_size=k, max_size=k))
        space = {"type": "box", "low": low, "high": [lo + draw(st.floats(0, 10)) for lo in low]}
    version = 2 if split == "axis" and "left" in tree else 1
    return Policy.from_dict({"format": "treevo-policy", "version": version, "observation_dim": n,
                             "action_space": space, "env_id": None, "tree": tree})


def on_linear_boundaries(policy, rng: np.random.Generator) -> list[np.ndarray]:
    """For each linear split, an observation whose value is exactly 0: the split's bias is moved to minus the
    core's own w·x there (a one-output linear leaf with bias 0 computes exactly that sum)."""
    spec = policy.to_dict()
    n, rows = spec["observation_dim"], []
    for node in nodes(spec["tree"]):
        if node["function"] == "linear" and "left" in node:
            x = np.round(rng.standard_normal(n), 3)
            probe = _core.Tree.from_dict({"function": "linear", "inputs": n, "outputs": 1,
                                          "weights": node["weights"][:n] + [0.0]})
            node["weights"][n] = -float(probe.activate(x)[0])
            rows.append(x)
    return Policy.from_dict(spec), rows


@needs_cc
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                  HealthCheck.too_slow])
@given(st.lists(policies(), min_size=1, max_size=6), st.integers(0, 2**32 - 1))
def test_random_trees_act_the_same_in_c_python_and_treevo_eval(tmp_path_factory, treevo_eval, drawn, seed):
    rng = np.random.default_rng(seed)
    tmp = tmp_path_factory.mktemp("random")
    cases = []
    for i, policy in enumerate(drawn):
        policy, boundary = on_linear_boundaries(policy, rng)
        batch = np.vstack([observations(policy, rng, rows=40), *boundary] if boundary else
                          [observations(policy, rng, rows=40)])
        path = tmp / f"policy{i}.json"
        policy.save(path)
        cases.append((path, policy, batch))
    check_same_actions(cases, tmp, treevo_eval)


@needs_cc
def test_a_split_value_exactly_zero_goes_left_and_nan_goes_right(tmp_path):
    leaf = lambda value: {"function": "constant", "inputs": 2, "outputs": 2, "weights": value}  # noqa: E731
    policy = Policy.from_dict({"format": "treevo-policy", "version": 2, "observation_dim": 2,
                               "action_space": {"type": "discrete", "n": 2}, "tree": {
                                   "function": "axis", "inputs": 2, "outputs": 1, "feature": 1, "weights": [0.5],
                                   "left": leaf([1.0, 0.0]), "right": leaf([0.0, 1.0])}})
    batch = np.array([[0.0, 0.5], [0.0, np.nextafter(0.5, 0)], [0.0, np.nan]])
    (c,) = run_c([("p", policy, "double")], [batch], tmp_path)
    assert c[:, 0].tolist() == [0.0, 1.0, 1.0]
    assert [policy.act(row) for row in batch[:2]] == [0, 1]
    for act in (policy.act, run_python(policy, tmp_path, "m").act):  # the module refuses NaN as Policy.act does
        with pytest.raises(ValueError, match=r"observation\[1\] is nan: a policy acts on finite observations only"):
            act(batch[2])


# -- float ---------------------------------------------------------------------------------------------------

def float_tolerance(node: dict, x: np.ndarray) -> np.ndarray:
    """The bound docs/cli.md states for --float, per output of `node` at the float observation x."""
    w, n = np.asarray(node["weights"]), len(x)
    if node["function"] == "axis":
        tol = np.array([6 * U * (abs(x[node["feature"]]) + abs(w[0]))])
    elif node["function"] == "constant":
        tol = U * np.abs(w)
    else:
        rows = w[:node["outputs"] * n].reshape(node["outputs"], n)
        tol = 2 * (n + 2) * U * (np.abs(w[node["outputs"] * n:]) + np.abs(rows * x).sum(axis=1))
        if node["function"] == "perceptron":
            tol = tol / 4 + 4 * U
    if "range" in node:
        tol = tol + U * (abs(node["range"][0]) + abs(node["range"][1]))
    return tol + TINY


def check_float_bound(policy, double: np.ndarray, single: np.ndarray, batch: np.ndarray) -> int:
    """Asserts the bound wherever it decides the action; returns on how many observations it did."""
    spec, checked = policy.to_dict(), 0
    space = spec["action_space"]
    for x, a_double, a_float in zip(batch, double, single):
        node, clear = spec["tree"], True
        while "left" in node:  # the double path; a split within the bound of 0 may go either way
            v = node["weights"][0]
            v = x[node["feature"]] - v if node["function"] == "axis" else float(
                np.dot(node["weights"][:len(x)], x) + node["weights"][len(x)])
            if "range" in node:
                v = min(max(v, node["range"][0]), node["range"][1])
            clear = clear and abs(v) > float_tolerance(node, x)[0]
            node = node["left"] if v >= 0 else node["right"]
        tol = float_tolerance(node, x)
        if not clear:
            continue
        if space["type"] == "discrete":
            y = policy.tree.activate(x)
            top = np.argsort(-y, kind="stable")[:2]
            if len(y) > 1 and y[top[0]] - y[top[1]] <= tol[top[0]] + tol[top[1]]:
                continue
            assert a_float[0] == a_double[0]
        else:
            low = np.asarray(space["low"])
            span = np.asarray(space["high"]) - low
            assert np.all(np.abs(a_float - a_double) <= np.abs(span) * tol + 4 * U * (np.abs(low) + np.abs(span)) + TINY)
        checked += 1
    return checked


@needs_cc
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(policies(), min_size=1, max_size=6), st.integers(0, 2**32 - 1))
def test_float_actions_stay_within_the_stated_bound(tmp_path_factory, drawn, seed):
    rng = np.random.default_rng(seed)
    batches = [observations(policy, rng, rows=60).astype(np.float32).astype(np.float64) for policy in drawn]
    headers = [(f"d{i}", p, "double") for i, p in enumerate(drawn)] + [(f"f{i}", p, "float")
                                                                       for i, p in enumerate(drawn)]
    results = run_c(headers, batches + batches, tmp_path_factory.mktemp("float"))
    for i, policy in enumerate(drawn):
        check_float_bound(policy, results[i], results[len(drawn) + i], batches[i])


def test_float_exports_of_the_committed_policies_stay_within_the_bound(committed):
    cases, double, single = committed
    checked = total = 0
    for (_, policy, batch), d, f in zip(cases, double, single):
        half = len(batch) // 2
        checked += check_float_bound(policy, d[half:], f, batch[half:])
        total += len(f)
    assert checked > 0.9 * total  # the bound decides almost every action, so it is tested


# -- the command ---------------------------------------------------------------------------------------------

def treevo(*args) -> tuple[int, str, str]:
    """`treevo export ARGS` in this process: (exit status, stdout, stderr)."""
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(["export", *map(str, args)])
    return status, out.getvalue(), err.getvalue()


LANDER = REPO / "results/lunar_lander/simplified/policy.json"


def test_the_header_names_the_env_the_rules_and_the_source_hash(tmp_path):
    out = tmp_path / "lander.h"
    status, _, err = treevo(LANDER, "--to", "c", "--name", "lander", "-o", out)
    assert status == 0, err
    header = out.read_text()
    assert hashlib.sha256(LANDER.read_bytes()).hexdigest() in header and "LunarLander-v3" in header
    assert "2.96*x + 0.534*y + 6.27*vx" in header  # treevo show's rules, with the env's names
    assert re.search(r"#define LANDER_OBSERVATION_DIM 8\b", header) and "#define LANDER_ACTION_DIM 1" in header
    assert "void lander_act(const double *observation, double *action)" in header
    assert re.findall(r"#include <(\w+\.h)>", header) == ["math.h"]
    status, python, _ = treevo(LANDER, "--to", "python")
    assert status == 0 and python.startswith('"""Exported by treevo') and "import numpy as np" in python


def test_an_existing_file_is_kept_without_overwrite(tmp_path):
    out = tmp_path / "p.h"
    out.write_text("mine")
    status, _, err = treevo(LANDER, "--to", "c", "-o", out)
    assert status == 2 and "exists; pass --overwrite" in err and out.read_text() == "mine"
    assert treevo(LANDER, "--to", "c", "-o", out, "--overwrite")[0] == 0
    assert out.read_text().startswith("/* Exported by treevo")


@pytest.mark.parametrize("name", ["1x", "my-policy", "int", "__x", "_Policy", ""])
def test_a_name_that_is_not_a_c_identifier_is_refused(name, tmp_path):
    status, _, err = treevo(LANDER, "--to", "c", "--name", name, "-o", tmp_path / "p.h")
    assert status == 2 and "--name: expected a C identifier" in err
    assert not (tmp_path / "p.h").exists()
    assert check_name("lander_2") == "lander_2"


def test_a_malformed_policy_is_refused_with_the_readers_error(tmp_path):
    bad = tmp_path / "bad.json"
    spec = Policy.load(LANDER).to_dict()
    spec["tree"]["left"]["weights"] = spec["tree"]["left"]["weights"][:-1]
    bad.write_text(__import__("json").dumps(spec))
    status, _, err = treevo(bad, "--to", "c")
    with pytest.raises(ValueError) as reader:
        Policy.load(bad)
    assert status == 2 and err.strip() == f"treevo export: error: {reader.value}"
    assert "tree.left.weights: expected 36 numbers, got 35" in err


@pytest.mark.parametrize("args, message", [
    (["--to", "python", "--float"], "--float: expected with --to c"),
    (["--to", "python", "--name", "x"], "--name: expected with --to c"),
    (["--to", "c", "--overwrite"], "--overwrite: expected with --out FILE"),
])
def test_options_that_do_not_fit_are_refused(args, message):
    status, _, err = treevo(LANDER, *args)
    assert status == 2 and message in err


def test_a_weight_beyond_a_float_is_refused_for_float():
    policy = Policy.from_dict({"format": "treevo-policy", "version": 1, "observation_dim": 1,
                               "action_space": {"type": "discrete", "n": 1},
                               "tree": {"function": "constant", "inputs": 1, "outputs": 1, "weights": [1e300]}})
    with pytest.raises(ValueError, match="beyond a float's range"):
        export(policy, "c", precision="float")
    assert "1e+300" in export(policy, "c")
