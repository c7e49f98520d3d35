"""treevo refine: a paired local search over axis thresholds and constant leaves' actions."""

import numpy as np
import pytest

import treevo
from treevo.cli import main
from treevo.envs import make_env, run_episode
from treevo.policy import Policy
from treevo.refine import THRESHOLD_STEPS, moves, refine, refine_seeds

ENV = "treevo/CartPole-v1"  # native: a round's episodes take milliseconds


def axis_policy(left_action: int, right_action: int, threshold: float = 0.0) -> Policy:
    """x[2] (the pole's angle) >= threshold: left leaf, else right leaf; each leaf one action."""
    def leaf(action):
        return {"function": "constant", "inputs": 4, "outputs": 2, "weights": np.eye(2)[action].tolist()}
    tree = treevo.Tree.from_dict({"function": "axis", "inputs": 4, "outputs": 1, "feature": 2,
                                  "weights": [threshold], "left": leaf(left_action), "right": leaf(right_action)})
    return Policy(tree, make_env(ENV).action_space, ENV)


def mean_return(policy: Policy, seeds: list[int]) -> float:
    env = make_env(ENV)
    return float(np.mean([run_episode(env, policy, s, 500).raw_return for s in seeds]))


def test_moves_are_every_threshold_step_and_every_other_action_of_each_leaf():
    policy = axis_policy(0, 0)
    found = moves(policy, policy.tree.get_weights(), np.array([1.0, 1.0, 0.5, 1.0]))
    thresholds = [m.weights[0] for m in found if m.node == 0]
    np.testing.assert_allclose(thresholds, [0.5 * s for s in THRESHOLD_STEPS])
    leaves = [m.weights[1:].tolist() for m in found if m.node != 0]
    assert leaves == [[0.0, 1.0, 1.0, 0.0], [1.0, 0.0, 0.0, 1.0]]  # each leaf in turn to action 1


def test_a_wrong_leaf_is_fixed_and_a_taken_round_gains_exactly_what_it_reports_on_its_check_seeds():
    policy = axis_policy(0, 0)  # pushes left whatever the pole does
    result = refine(policy, None, rounds=1, screen=8, verify=12, candidates=4, workers=1)
    (round_,) = result.rounds
    assert round_.moves and round_.gain > 0
    refined = result.policy
    assert refined.tree.to_dict().keys() == policy.tree.to_dict().keys()
    assert refined.tree.num_weights == policy.tree.num_weights and refined.tree.axis_features().tolist() == [2, -1, -1, -1, -1]
    check = round_.check
    assert mean_return(refined, check) - mean_return(policy, check) == pytest.approx(round_.gain)
    assert mean_return(refined, check) == pytest.approx(round_.score)
    # Balancing needs the leaves to push towards the side the pole falls to.
    assert [int(np.argmax(refined.tree.get_weights()[i:i + 2])) for i in (1, 3)] == [1, 0]


def test_no_round_takes_a_move_that_lost_on_its_check_seeds_and_the_search_is_reproducible():
    policy = axis_policy(1, 0, threshold=0.15)  # balances, with its threshold off
    runs = [refine(policy, None, rounds=3, screen=6, verify=8, candidates=3, seed=5, workers=1) for _ in range(2)]
    for r in runs[0].rounds:
        assert (r.gain > 0) == bool(r.moves)
    np.testing.assert_array_equal(runs[0].policy.tree.get_weights(), runs[1].policy.tree.get_weights())
    assert runs[0].env_steps == runs[1].env_steps > 0


def test_a_tree_with_nothing_to_move_is_refused_by_name():
    tree = treevo.Tree(4, 2, leaf="perceptron", seed=0)
    with pytest.raises(ValueError, match="axis thresholds and discrete constant leaves; the tree has neither"):
        refine(Policy(tree, make_env(ENV).action_space, ENV), None)


@pytest.mark.parametrize("kwargs, message", [
    ({"rounds": 0}, "--rounds: expected at least 1, got 0"),
    ({"screen": 1}, "--screen: expected at least 2, got 1"),
    ({"verify": 1}, "--verify: expected at least 2, got 1"),
    ({"candidates": 0}, "--candidates: expected at least 1, got 0"),
])
def test_bad_arguments_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        refine(axis_policy(0, 0), None, **kwargs)


def test_cli_writes_the_refined_tree_and_refuses_to_overwrite(tmp_path, capsys):
    source = tmp_path / "axis.json"
    axis_policy(0, 0).save(source)
    args = ["refine", str(source), "--rounds", "1", "--screen", "4", "--verify", "4", "--workers", "1", "--quiet"]
    assert main(args) == 0
    out = tmp_path / "axis-refined.json"
    assert f"{out}: " in capsys.readouterr().out
    assert Policy.load(out).tree.split == "axis"
    assert main(args) == 2
    assert "exists; pass --overwrite" in capsys.readouterr().err
    assert main(args + ["--overwrite"]) == 0
    assert main(["refine", str(source), "--rounds", "0", "--out", str(tmp_path / "x.json")]) == 2
    assert not (tmp_path / "x.json").exists()


class _FakeEvaluator:
    """Returns row[0] + a per-seed offset (the same for every row: paired noise cancels)."""

    def __init__(self):
        self.calls = []

    def evaluate(self, rows, seeds):
        from treevo.runner import Episodes
        self.calls.append((len(rows), len(seeds)))
        out = Episodes.empty(len(rows), len(seeds))
        out.raw_returns[:] = rows[:, :1] + np.asarray(seeds, dtype=float)[None, :] % 7
        out.lengths[:] = 1
        return out


def test_successive_halving_keeps_the_best_moves_and_doubles_the_seeds_each_stage():
    from treevo.refine import Move, _screen
    gains = np.random.default_rng(0).permutation(40).astype(float)
    options = [Move(i, np.array([g]), str(i)) for i, g in enumerate(gains)]
    evaluator, stages = _FakeEvaluator(), []
    top, base, steps, last = _screen(evaluator, np.array([0.0]), options, 3, 5,
                                     lambda stage, n: stages.append((stage, n)) or list(range(100 * stage, 100 * stage + n)))
    assert [gains[j] for j in top] == [39, 38, 37, 36, 35]
    assert stages == [(0, 3), (1, 6), (2, 12), (3, 24)] and last == 3
    assert evaluator.calls == [(41, 3), (21, 6), (11, 12), (6, 24)]  # the current tree and the moves left
    assert steps == 41 * 3 + 21 * 6 + 11 * 12 + 6 * 24 and base.tolist() == [0.0, 1.0, 2.0]


def test_each_move_names_its_node():
    policy = axis_policy(0, 0)
    texts = [m.text for m in moves(policy, policy.tree.get_weights(), np.ones(4))]
    assert texts[0] == "axis split 1 (x2): threshold 0 -> -0.3"
    assert texts[-2:] == ["constant leaf 1: action 0 -> 1", "constant leaf 2: action 0 -> 1"]
