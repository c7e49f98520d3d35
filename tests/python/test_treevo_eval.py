"""treevo-eval, the C++ evaluator, against Python: the golden files of
tests/golden/ (actions equal Policy.act's), malformed files and bad stdin lines
(messages naming the field or line, non-zero exits), and episode returns on
native envs (equal to the Python loop's for the same seeds).

The binary is conftest.py's treevo_eval: $TREEVO_EVAL (ctest sets it), else the newest build under
build/*/cpp/tools/, else treevo-eval on PATH; without one, the tests that run
it are skipped.
"""

from __future__ import annotations

import json
import re
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest
from native_episodes import GYM_SEEDS_ARE_NATIVE_SEEDS, SEEDING_MISMATCH, python_rollouts

from treevo import Policy, _core
from treevo.seeds import held_out as held_out_seeds
from treevo.held_out import evaluate_policy

REPO = Path(__file__).resolve().parents[2]
GOLDEN = REPO / "tests" / "golden"
CASES = sorted(p.name.removesuffix(".policy.json") for p in GOLDEN.glob("*.policy.json"))
NATIVE_CASES = [c for c in CASES if (Policy.load(GOLDEN / f"{c}.policy.json").env_id or "").startswith("treevo/")]


@pytest.fixture(scope="module")
def evaluator(treevo_eval) -> Path:
    if treevo_eval is None:
        pytest.skip("treevo-eval is not built: configure with -DTREEVO_BUILD_TOOLS=ON (needs nlohmann-json3-dev), "
                    "or set TREEVO_EVAL to the binary")
    return treevo_eval


def run(evaluator: Path, *args: str, stdin: str = "") -> subprocess.CompletedProcess:
    return subprocess.run([str(evaluator), *map(str, args)], input=stdin, capture_output=True, text=True, timeout=120)


def golden(case: str) -> tuple[Path, list[str], list[str]]:
    policy = GOLDEN / f"{case}.policy.json"
    observations = (GOLDEN / f"{case}.obs.txt").read_text().splitlines()
    actions = (GOLDEN / f"{case}.actions.txt").read_text().splitlines()
    return policy, observations, actions


def parse_observation(line: str) -> np.ndarray:
    return np.array([float(t) for t in line.replace(",", " ").split()])


def assert_actions_equal(got: list[str], expected: list[str], discrete: bool) -> None:
    assert len(got) == len(expected)
    for i, (g, e) in enumerate(zip(got, expected), start=1):
        if discrete:
            assert re.fullmatch(r"-?\d+", g), f"line {i}: {g!r} is not an integer"
            assert int(g) == int(e), f"line {i}"
        else:
            # Full precision: every float reads back to exactly Python's double.
            assert [float(x) for x in g.split(" ")] == [float(x) for x in e.split(" ")], f"line {i}"


# -- golden files: both readers, the same actions ------------------------------------------

def test_there_are_golden_cases_of_each_kind():
    kinds = {Policy.load(GOLDEN / f"{c}.policy.json").action_space.type for c in CASES}
    assert kinds == {"discrete", "box"}
    assert any(Policy.load(GOLDEN / f"{c}.policy.json").tree.num_nodes >= 7 for c in CASES)


@pytest.mark.parametrize("case", CASES)
def test_python_reproduces_the_golden_actions(case):
    path, observations, expected = golden(case)
    policy = Policy.load(path)
    discrete = policy.action_space.type == "discrete"
    got = [str(a) if discrete else " ".join(repr(float(x)) for x in a)
           for a in (policy.act(parse_observation(line)) for line in observations)]
    assert_actions_equal(got, expected, discrete)


@pytest.mark.parametrize("case", CASES)
def test_evaluator_stdin_actions_equal_policy_act(evaluator, case):
    path, observations, expected = golden(case)
    result = run(evaluator, path, "--stdin", stdin="\n".join(observations) + "\n")
    assert result.returncode == 0, result.stderr
    discrete = Policy.load(path).action_space.type == "discrete"
    assert_actions_equal(result.stdout.splitlines(), expected, discrete)


def test_evaluator_answers_each_line_before_the_next_arrives(evaluator):
    # A controlling program writes one observation and waits for its action.
    path, observations, expected = golden("cartpole_grown")
    process = subprocess.Popen([str(evaluator), str(path), "--stdin"], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, text=True)
    answers: list[str] = []

    def converse() -> None:
        for line in observations[:20]:
            process.stdin.write(line + "\n")
            process.stdin.flush()
            answers.append(process.stdout.readline().strip())

    talker = threading.Thread(target=converse, daemon=True)
    talker.start()
    talker.join(timeout=60)
    hung = talker.is_alive()
    process.kill() if hung else process.stdin.close()
    process.wait(timeout=10)
    assert not hung, "treevo-eval did not answer a line before the next (not flushed?)"
    assert answers == expected[:20]


def test_windows_line_endings_are_accepted(evaluator):
    path, observations, expected = golden("pendulum_box")
    result = run(evaluator, path, "--stdin", stdin="\r\n".join(observations[:5]) + "\r\n")
    assert result.returncode == 0, result.stderr
    assert_actions_equal(result.stdout.splitlines(), expected[:5], discrete=False)


# -- bad stdin lines -------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("bad_line", "message"),
    [
        ("0.1 0.2 0.3", "stdin line 3: expected 4 numbers (the policy's observation_dim), got 3"),
        ("0.1 0.2 0.3 0.4 0.5", "stdin line 3: expected 4 numbers (the policy's observation_dim), got 5"),
        ("", "stdin line 3: expected 4 numbers (the policy's observation_dim), got 0"),
        ("0.1 0.2 abc 0.4", "stdin line 3: value 3 'abc' is not a number"),
        ("0.1 0.2 1.5x 0.4", "stdin line 3: value 3 '1.5x' is not a number"),
        ("0.1 nan 0.3 0.4", "stdin line 3: value 2 'nan' is not a finite number"),
        ("0.1 0.2 -inf 0.4", "stdin line 3: value 3 '-inf' is not a finite number"),
        ("0.1,,0.3,0.4", "stdin line 3: value 2 is empty"),
        ("0.1,0.2,0.3,0.4,", "stdin line 3: value 5 is empty (the line ends with a comma)"),
        ("1e999 0 0 0", "stdin line 3: value 1 '1e999' is out of range"),
        ("0 0 0 1e-400x", "stdin line 3: value 4 '1e-400x' is not a number"),
        # Echoed as a short printable excerpt: a NUL neither cuts the message nor reaches the terminal.
        ("0 0 0 1\x002", "stdin line 3: value 4 '1\\x002' is not a number"),
        ("0 0 0 1\x1b[2J", "stdin line 3: value 4 '1\\x1b[2J' is not a number"),
        ("0 0 0 " + "7" * 5000 + "x", "stdin line 3: value 4 '" + "7" * 40 + "... (5001 bytes)' is not a number"),
    ],
)
def test_a_bad_observation_line_stops_with_its_line_number(evaluator, bad_line, message):
    path, observations, expected = golden("cartpole_grown")
    lines = observations[:2] + [bad_line] + observations[2:5]
    result = run(evaluator, path, "--stdin", stdin="\n".join(lines) + "\n")
    assert result.returncode == 2
    assert message in result.stderr
    assert result.stdout.splitlines() == expected[:2]  # the lines before were answered, none after


def test_values_below_a_doubles_range_read_as_python_reads_them(evaluator):
    # float() gives 0.0 for 1e-400 and the nearest subnormal for 1e-320; so does --stdin.
    path = GOLDEN / "pendulum_box.policy.json"
    policy = Policy.load(path)
    lines = [" ".join(["1e-400"] * policy.observation_dim), " ".join(["-1e-320"] * policy.observation_dim),
             " ".join(["4.9e-324"] * policy.observation_dim)]
    result = run(evaluator, path, "--stdin", stdin="\n".join(lines) + "\n")
    assert result.returncode == 0, result.stderr
    got = [[float(x) for x in line.split()] for line in result.stdout.splitlines()]
    assert got == [list(policy.act(parse_observation(line))) for line in lines]
    assert parse_observation(lines[0]).tolist() == [0.0] * policy.observation_dim


# -- malformed policy files: the core's one validation, named by field -----------------------

def mutate(spec: dict, keys: list[str], value: object = None, *, delete: bool = False) -> dict:
    node = spec
    for key in keys[:-1]:
        node = node[key]
    if delete:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return spec


MALFORMED = {
    "missing_observation_dim": (["observation_dim"], None, True),
    "wrong_format": (["format"], "something-else", False),
    "version_as_string": (["version"], "1", False),
    "unknown_field": (["extra"], 1, False),
    "action_space_type": (["action_space", "type"], "multi", False),
    "nested_function": (["tree", "left", "function"], "cubic", False),
    "short_weights": (["tree", "right", "weights"], [0.5], False),
    "weight_not_a_number": (["tree", "weights"], [0.1, "x", 0.2, 0.3, 0.4], False),
    "learnable_not_a_bool": (["tree", "learnable"], 1, False),
    "observation_dim_mismatch": (["observation_dim"], 5, False),
    "missing_child": (["tree", "right"], None, True),
}


@pytest.mark.parametrize("name", sorted(MALFORMED))
def test_a_malformed_policy_file_gets_the_python_readers_message(evaluator, tmp_path, name):
    keys, value, delete = MALFORMED[name]
    spec = json.loads((GOLDEN / "cartpole_grown.policy.json").read_text())
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(mutate(spec, keys, value, delete=delete), indent=1))
    with pytest.raises(ValueError) as python_error:
        Policy.load(path)
    result = run(evaluator, path, "--stdin")
    assert result.returncode == 1
    # The two readers hand the same spec to the same C++ validation.
    assert result.stderr.strip() == f"treevo-eval: {python_error.value}"
    assert str(path) in result.stderr


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ('{\n "format": "treevo-policy",\n "version": 1,,\n}', "line 3, column"),
        ('{\n "format": "treevo-policy"\n "version": 1}', "line 3, column"),
        ("", "line 1, column"),
        ('{"format": "treevo-policy", "weights": [NaN]}', "line 1, column"),
    ],
)
def test_malformed_json_names_line_and_column(evaluator, tmp_path, text, where):
    path = tmp_path / "bad.json"
    path.write_text(text)
    result = run(evaluator, path)
    assert result.returncode == 1
    assert f"{path}: not valid JSON: parse error at {where}" in result.stderr


def test_a_missing_policy_file_is_named(evaluator, tmp_path):
    result = run(evaluator, tmp_path / "nope.json")
    assert result.returncode == 1
    assert f"{tmp_path / 'nope.json'}: cannot read the policy file: No such file or directory" in result.stderr


@pytest.mark.parametrize(("env", "problem"), [("nope/X-v1", 'no native environment "nope/X-v1": expected one of '),
                                              ("Pendulum-v1", "a policy for Pendulum-v1 must take 3 observation values")])
def test_an_env_the_policy_cannot_play_is_named_with_the_policy_file(evaluator, env, problem):
    policy = GOLDEN / "cartpole_grown.policy.json"
    result = run(evaluator, policy, "--env", env, "--episodes", "1")
    assert result.returncode == 1 and result.stdout == ""
    assert result.stderr.startswith(f"treevo-eval: {policy}: {problem}") and result.stderr.count("\n") == 1


def test_a_big_integer_reads_as_python_reads_it(evaluator, tmp_path):
    # Beyond int64: both readers see a double, and reject it in the same words.
    spec = json.loads((GOLDEN / "cartpole_grown.policy.json").read_text())
    spec["tree"]["activations"] = 2**64 + 1
    path = tmp_path / "big.json"
    path.write_text(json.dumps(spec))
    with pytest.raises(ValueError) as python_error:
        Policy.load(path)
    result = run(evaluator, path, "--stdin")
    assert result.stderr.strip() == f"treevo-eval: {python_error.value}"


# -- episodes on native envs -----------------------------------------------------------------

@pytest.mark.parametrize("case", NATIVE_CASES)
def test_episode_returns_equal_the_python_loop(evaluator, case):
    path = GOLDEN / f"{case}.policy.json"
    policy = Policy.load(path)
    result = run(evaluator, path, "--episodes", "6", "--seed", "3", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    seeds = held_out_seeds(3, 6)
    returns, lengths = python_rollouts(policy, policy.env_id, seeds)
    assert report["seeds"] == seeds
    assert report["returns"] == returns.tolist()
    assert report["lengths"] == lengths.tolist()
    native_returns, _ = _core.native_rollouts(policy, policy.env_id, seeds)
    assert report["returns"] == native_returns.tolist()
    # The statistics `treevo eval` reports (summed in another order: equal to rounding).
    assert report["mean"] == pytest.approx(float(returns.mean()), rel=1e-12, abs=1e-12)
    assert report["std"] == pytest.approx(float(returns.std()), rel=1e-9, abs=1e-12)
    assert (report["min"], report["max"]) == (float(returns.min()), float(returns.max()))
    assert report["mean_length"] == pytest.approx(float(lengths.mean()), rel=1e-12)
    assert report["env_id"] == policy.env_id and report["episodes"] == 6


# Not strict: where every episode runs to the time limit at a constant reward,
# the returns agree whichever episodes were played.
@pytest.mark.xfail(not GYM_SEEDS_ARE_NATIVE_SEEDS, reason=SEEDING_MISMATCH, strict=False)
@pytest.mark.parametrize("case", NATIVE_CASES)
def test_the_report_equals_python_treevo_eval(evaluator, case):
    path = GOLDEN / f"{case}.policy.json"
    result = run(evaluator, path, "--episodes", "5", "--seed", "11", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    python = evaluate_policy(Policy.load(path), episodes=5, seed=11)  # on gym.make(env_id)
    assert report["returns"] == python.returns.tolist()
    assert report["lengths"] == python.lengths.tolist()
    for key, value in python.as_dict().items():
        assert report[key] == value, key


def test_text_report_and_max_steps(evaluator):
    path = GOLDEN / "pendulum_box.policy.json"
    result = run(evaluator, path, "--episodes", "3", "--max-steps", "25")
    assert result.returncode == 0, result.stderr
    assert re.fullmatch(r"treevo/Pendulum-v1: 3 episodes, return -?\d+\.\d\d ± \d+\.\d\d "
                        r"\(min -?\d+\.\d\d, max -?\d+\.\d\d\), mean length 25\.0\n", result.stdout), result.stdout


def test_env_flag_overrides_and_fills_in_the_env(evaluator):
    path = GOLDEN / "box_wide_linear.policy.json"  # names no env
    result = run(evaluator, path)
    assert result.returncode == 1
    assert "the policy names no environment; pass --env" in result.stderr
    path = GOLDEN / "cartpole_grown.policy.json"
    result = run(evaluator, path, "--env", "CartPole-v1", "--episodes", "2", "--json")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["env_id"] == "CartPole-v1"


def test_an_env_that_does_not_fit_the_policy_is_an_error(evaluator):
    result = run(evaluator, GOLDEN / "cartpole_grown.policy.json", "--env", "treevo/Pendulum-v1")
    assert result.returncode == 1
    assert "must take 3 observation values; this tree takes 4" in result.stderr
    result = run(evaluator, GOLDEN / "cartpole_grown.policy.json", "--env", "treevo/NoSuch-v0")
    assert result.returncode == 1
    assert "NoSuch-v0" in result.stderr


# -- bench and the command line --------------------------------------------------------------

def test_bench_reports_activations_per_second(evaluator):
    result = run(evaluator, GOLDEN / "acrobot_flags.policy.json", "--bench", "--seconds", "0.05", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["activations"] > 0 and report["activations_per_second"] > 0
    assert report["ns_per_activation"] == pytest.approx(1e9 / report["activations_per_second"])
    text = run(evaluator, GOLDEN / "acrobot_flags.policy.json", "--bench", "--seconds", "0.05")
    assert "activations/s" in text.stdout and "ns per activation" in text.stdout


def test_help_documents_the_modes(evaluator):
    result = run(evaluator, "--help")
    assert result.returncode == 0
    for flag in ("--env", "--episodes", "--seed", "--json", "--stdin", "--bench", "--max-steps"):
        assert flag in result.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--frobnicate"], "unknown option '--frobnicate'"),
        ([], "missing the POLICY file"),
        (["--episodes", "0"], "--episodes expects an integer >= 1, got '0'"),
        (["--episodes", "ten"], "--episodes expects an integer >= 1"),
        (["--seed", "-1"], "--seed expects an integer >= 0"),
        (["--env"], "--env needs a value"),
        (["--stdin", "--bench"], "choose one"),
        (["--stdin", "--episodes", "3"], "--episodes does not apply to --stdin"),
        (["--stdin", "--json"], "--json does not apply to --stdin"),
        (["--seconds", "1"], "--seconds does not apply to episode evaluation"),
        (["another.json"], "unexpected argument 'another.json'"),
    ],
)
def test_command_line_errors_exit_2_with_a_message(evaluator, args, message):
    policy = [] if args == [] else [str(GOLDEN / "cartpole_grown.policy.json")]
    result = run(evaluator, *policy, *args)
    assert result.returncode == 2
    assert message in result.stderr
    assert "--help" in result.stderr
