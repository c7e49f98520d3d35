"""The training loop end to end on CartPole: growth, warm start, restarts, resume, backends, files."""

import contextlib
import dataclasses
import json
import math
import re
import signal

import gymnasium as gym
import numpy as np
import pytest
from threadpoolctl import threadpool_info

import treevo
import treevo.evaluation
import treevo.train
from treevo.config import ConfigError, load_config
from treevo.seeds import generation_seeds
from treevo.evaluation import NativeEvaluator, SerialEvaluator
from treevo.rundir import RunDir, read_metrics
from treevo.runner import fitness
from treevo.search import Candidate
from treevo.train import HeldInterrupt, Stopped, Trainer, train

CARTPOLE = "configs/cartpole.toml"
# Small and growing: no target, growth after a single stagnating generation per 10 weights.
GROWING = ["budget.target=none", "growth.stagnation_factor=0.1", "growth.max_nodes=7", "env.max_steps=200",
           "optimizer.popsize=6", "budget.confirm_episodes=0", "evaluation.backend=serial"]


def config(*overrides, generations=12):
    return load_config(CARTPOLE, [*GROWING, f"budget.generations={generations}", *overrides])


def recording(trainer, note=lambda: None):
    """Every evaluation `trainer` makes from here, as (population, seeds, episodes, note())."""
    calls = []
    original = trainer.evaluator.evaluate
    def recorded(population, seeds):
        noted = note()  # before the evaluation, while the optimiser is where it was asked
        episodes = original(population, seeds)
        calls.append((population.copy(), list(seeds), episodes, noted))
        return episodes
    trainer.evaluator.evaluate = recorded
    return calls


@contextlib.contextmanager
def restarting_trainer(path, *overrides, **kwargs):
    """A Trainer of the small config on one leaf with restarts, its evaluator closed after."""
    trainer = Trainer(config("growth.strategy=none", "optimizer.restarts=3", *overrides, **kwargs), path)
    try:
        yield trainer
    finally:
        trainer.evaluator.close()


def strip_time(rows):
    return [{k: v for k, v in r.items() if k != "elapsed_s"} for r in rows]


def test_run_writes_metrics_policies_and_checkpoint(tmp_path):
    summary = train(config(), tmp_path)
    rows = read_metrics(tmp_path)
    assert summary.stop_reason == "generations" and len(rows) == 12
    required = {"generation", "evaluations", "env_steps", "elapsed_s", "nodes", "weights", "best", "mean",
                "median", "worst", "sigma", "grew"}
    assert all(required <= set(r) for r in rows)
    assert [r["generation"] for r in rows] == list(range(12))
    assert rows[-1]["evaluations"] == 12 * 6
    assert any(r["grew"] for r in rows), "the growing config must grow"
    assert (tmp_path / "checkpoint.pkl").exists() and (tmp_path / "config.toml").exists()
    sizes = sorted(p.name for p in (tmp_path / "policies").iterdir())
    assert "best.json" in sizes and "nodes-01.json" in sizes and "nodes-03.json" in sizes
    counts = json.loads((tmp_path / "activations.json").read_text())
    assert counts["counts"][0] > 0 and len(counts["counts"]) == counts["nodes"]
    assert not list(tmp_path.rglob("*.tmp"))


def test_best_fitness_right_after_growth_equals_the_best_before(tmp_path):
    trainer = Trainer(config(), tmp_path)
    try:
        for _ in range(3):
            trainer._generation(0.0)
        before, nodes = trainer.state.best, trainer.tree.num_nodes
        old_mean = trainer.state.optimizer.mean.copy()
        trainer._grow()
        assert trainer.tree.num_nodes == nodes + 2
        again = trainer.evaluator.evaluate(trainer.state.best.policy[None, :], before.seeds)
        assert fitness(again)[0] == before.score  # the grown tree plays the same policy
        assert trainer.state.best.score == before.score and trainer.state.best.seeds == before.seeds
        assert trainer.state.optimizer.dim == trainer.tree.num_weights > old_mean.size
    finally:
        trainer.evaluator.close()


def grown_at(rows, stagnation, cma, window=3, factor=0.1, max_nodes=7):
    """The generations a run with these rules grows at, replayed from its rows."""
    grown, since, best, medians, record = [], 0, -math.inf, [], -math.inf
    for r in rows:
        improved = r["generation_best"] > best
        best = max(best, r["generation_best"])
        if stagnation == "median":
            medians = (medians + [r["median"]])[-window:]
            improved = np.mean(medians) > record
            record = max(record, np.mean(medians))
        since = 0 if improved else since + 1
        if since >= math.ceil(factor * r["weights"]) and r["nodes"] + 2 <= max_nodes:
            grown.append(r["generation"])
            since, medians, record = 0, [], -math.inf
            best = -math.inf if cma == "reset" else best
    return grown


@pytest.mark.parametrize("cma", ["warm", "reset"])
def test_median_stagnation_grows_when_the_windowed_median_stops_setting_records(tmp_path, cma):
    train(config("growth.stagnation=median", "growth.stagnation_window=3", f"growth.cma={cma}",
                 generations=40), tmp_path)
    rows = read_metrics(tmp_path)
    grown = [r["generation"] for r in rows if r["grew"]]
    assert grown and grown == grown_at(rows, "median", cma)
    assert grown != grown_at(rows, "best", cma)  # the best alone would have grown elsewhere


def test_a_search_that_stagnates_and_cannot_grow_restarts_with_a_larger_population(tmp_path):
    train(config("growth.max_nodes=3", "optimizer.restarts=2", "optimizer.restart_popsize=1.5",
                 generations=40), tmp_path)
    rows = read_metrics(tmp_path)
    restarted = [r for r in rows if r.get("restarted")]
    assert len(restarted) == 2  # no more than optimizer.restarts
    assert all(r["nodes"] == 3 and r["nodes_after"] == 1 for r in restarted)  # grown to max_nodes first
    # Each generation evaluates the population and nothing else (no confirmation): 6, then 9, then 14.
    sizes = [b["evaluations"] - a["evaluations"] for a, b in zip([{"evaluations": 0}, *rows], rows)]
    after = [rows.index(r) + 1 for r in restarted]
    assert set(sizes[:after[0]]) == {6} and set(sizes[after[0]:after[1]]) == {9} and set(sizes[after[1]:]) == {14}
    assert [r["nodes"] for r in rows[after[0]:after[0] + 1]] == [1]
    # The rule, replayed from the rows: a stagnated search grows while it can, then restarts (forgetting its best).
    since, best, grown, restarts = 0, -math.inf, [], []
    for r in rows:
        since = 0 if r["generation_best"] > best else since + 1
        best = max(best, r["generation_best"])
        if since >= math.ceil(0.1 * r["weights"]):
            if r["nodes"] + 2 <= 3:
                grown.append(r["generation"])
            elif len(restarts) < 2:
                restarts.append(r["generation"])
                best = -math.inf
            else:
                continue
            since = 0
    assert grown == [r["generation"] for r in rows if r["grew"]] and len(grown) == 3
    assert restarts == [r["generation"] for r in restarted]
    # The rows are strict JSON: a restarted search has no best yet, written null (not -Infinity).
    def refuse(constant):
        raise ValueError(f"not JSON: {constant}")
    lines = (tmp_path / "metrics.jsonl").read_text().splitlines()
    assert [json.loads(line, parse_constant=refuse) for line in lines] == rows
    assert all(r["best"] is None for r in restarted)


def test_an_odd_ars_popsize_in_the_config_is_still_an_error_with_restarts(tmp_path):
    with pytest.raises(ValueError, match="popsize must be even, got 7"):
        Trainer(config("optimizer.kind=ars", "optimizer.popsize=7", "optimizer.restarts=2"), tmp_path)


def test_the_final_confirmation_keeps_the_better_of_this_search_and_one_that_restarted(tmp_path):
    with restarting_trainer(tmp_path, "budget.target=475", "budget.confirm_episodes=3") as trainer:
        for _ in range(4):
            trainer._generation(0.0)
        assert trainer._end_search() == trainer.state.restart_best.score < 475
        trainer._restart()
        ended, ended_policy = trainer.state.restart_best.score, trainer.state.restart_best.policy
        for _ in range(2):
            trainer._generation(0.0)
        calls = recording(trainer)
        score = trainer._confirm(final=True)
        (_, _, played, _), = calls
        this_search = float(played.raw_returns.mean(axis=1).max())
        assert score == max(ended, this_search)
        saved = json.loads((tmp_path / "policies/best.json").read_text())
        assert (saved["tree"] == ended_policy["tree"]) == (ended > this_search)


def test_a_search_that_ends_on_target_is_the_run_s_best_and_not_kept_for_later(tmp_path):
    with restarting_trainer(tmp_path, "budget.target=9", "budget.confirm_episodes=3") as trainer:
        trainer._generation(0.0)
        calls = recording(trainer)
        score = trainer._end_search()
        (_, _, played, _), = calls
        assert score >= 9 and score == float(played.raw_returns.mean(axis=1).max())
        assert trainer.state.restart_best is None and trainer.state.overall.score == score


def test_a_run_stops_on_target_when_the_search_that_would_restart_confirms_it(tmp_path):
    # No generation's best reaches this target, so only the confirmation of the search that
    # stagnated can: played for real, then scored as if it passed.
    with restarting_trainer(tmp_path, "budget.target=1e9", "budget.confirm_episodes=3", generations=40) as trainer:
        play = trainer._play_confirmation
        trainer._play_confirmation = lambda: dataclasses.replace(play(), score=1e9)
        summary = trainer.run_loop()
    rows = read_metrics(tmp_path)
    assert summary.stop_reason == "target" and summary.best == 1e9 and rows[-1]["confirmed"] == 1e9
    assert not any(r.get("restarted") for r in rows) and len(rows) < 40


def test_reset_growth_forgets_the_best(tmp_path):
    trainer = Trainer(config("growth.cma=reset"), tmp_path)
    try:
        trainer._generation(0.0)
        seeds = trainer.state.best.seeds
        trainer._grow()
        assert trainer.state.best == Candidate(seeds=seeds)  # the episodes it was chosen on stay, for a profile
    finally:
        trainer.evaluator.close()


@pytest.mark.parametrize("stagnation", [[], ["growth.stagnation=median", "growth.stagnation_window=4"],
                                        ["growth.max_nodes=3", "optimizer.restarts=3"],
                                        # a stop short of the target confirms best and mean: the stop's, not the search's
                                        ["budget.target=1e9", "budget.confirm_episodes=3"]])
def test_resume_continues_exactly_as_uninterrupted(tmp_path, stagnation):
    whole, part = tmp_path / "whole", tmp_path / "part"
    train(config(*stagnation, generations=16), whole)
    train(config(*stagnation, generations=7), part)
    stopped_at = read_metrics(part)[-1]["env_steps"]
    resumed = load_config(part / "config.toml", ["budget.generations=16"])
    train(resumed, part, resume=True)
    part_rows, whole_rows = read_metrics(part), read_metrics(whole)
    # The same run and the same steps, but for the stopped run's last row: the episodes it played to profile its
    # best are reported beside its env steps, not in them; a stop short of the target confirms a last time, which
    # counts in that row and not in what the resumed run counts on from.
    final_confirmation = stopped_at - whole_rows[6]["env_steps"]
    assert (final_confirmation > 0) == ("budget.target=1e9" in stagnation) and part_rows[6]["profile_steps"] > 0
    assert [r["env_steps"] for r in part_rows] == [r["env_steps"] + (final_confirmation if r["generation"] == 6 else 0)
                                                   for r in whole_rows]
    stop_only = {("confirmed", 6), ("profile_steps", 6)}
    steps = {"elapsed_s", "env_steps"}
    assert [{k: v for k, v in r.items() if k not in steps and (k, r["generation"]) not in stop_only}
            for r in part_rows] == [{k: v for k, v in r.items() if k not in steps} for r in whole_rows]
    assert json.loads((part / "policies/best.json").read_text()) == json.loads(
        (whole / "policies/best.json").read_text())


def test_a_stopped_run_resumed_with_its_own_budget_keeps_the_stop_s_confirmation(tmp_path):
    stopped = train(config("budget.target=1e9", "budget.confirm_episodes=3", generations=5), tmp_path)
    assert "confirmed" in read_metrics(tmp_path)[-1]
    again = train(load_config(tmp_path / "config.toml"), tmp_path, resume=True)
    assert (again.generations, again.best) == (stopped.generations, stopped.best) and len(read_metrics(tmp_path)) == 5


def test_a_run_a_signal_stopped_as_its_budget_ran_out_resumes_to_the_stop_it_would_have_made(tmp_path, monkeypatch):
    # Stopped mid-search, then resumed with a budget already spent: it still plays the stop's last confirmation
    # (and profile), instead of keeping the best single sample as its policy.
    short = ["budget.target=1e9", "budget.confirm_episodes=3"]
    whole = train(config(*short, generations=7), tmp_path / "whole")
    trainer = Trainer(config(*short, generations=16), tmp_path / "part")

    class SignalledInGeneration6(HeldInterrupt):  # as the handler records a SIGTERM, none sent to this process
        def __enter__(self):
            self._previous = {}
            return self

        @property
        def signum(self):
            return signal.SIGTERM if trainer.state.generation >= 7 else None

    monkeypatch.setattr(treevo.train, "HeldInterrupt", SignalledInGeneration6)
    with pytest.raises(Stopped):
        trainer.run_loop()
    monkeypatch.undo()
    part = tmp_path / "part"
    assert len(read_metrics(part)) == 7 and "confirmed" not in read_metrics(part)[-1]
    resumed = train(load_config(part / "config.toml", ["budget.generations=7"]), part, resume=True)
    assert (resumed.stop_reason, resumed.best, resumed.env_steps) == (whole.stop_reason, whole.best, whole.env_steps)
    assert "confirmed" in read_metrics(part)[-1]
    assert strip_time(read_metrics(part)) == strip_time(read_metrics(tmp_path / "whole"))
    assert json.loads((part / "policies/best.json").read_text()) == json.loads(
        (tmp_path / "whole/policies/best.json").read_text())
    rows = read_metrics(part)
    train(load_config(part / "config.toml", ["budget.generations=7"]), part, resume=True)  # now a finished run
    assert read_metrics(part) == rows


def test_a_run_that_reached_its_target_resumed_runs_nothing_unless_the_target_is_raised(tmp_path):
    reached = train(load_config(CARTPOLE, ["evaluation.backend=serial", "budget.target=150.0"]), tmp_path)
    assert reached.stop_reason == "target"
    rows, best = read_metrics(tmp_path), (tmp_path / "policies/best.json").read_text()
    again = train(load_config(tmp_path / "config.toml"), tmp_path, resume=True)
    assert (again.stop_reason, again.generations) == ("target", reached.generations)
    assert read_metrics(tmp_path) == rows and (tmp_path / "policies/best.json").read_text() == best
    raised = train(load_config(tmp_path / "config.toml", ["budget.target=1e9", f"budget.generations={reached.generations + 3}"]),
                   tmp_path, resume=True)
    assert raised.stop_reason == "generations" and len(read_metrics(tmp_path)) == reached.generations + 3


def split_kinds(node):
    return [] if "left" not in node else [node["function"], *split_kinds(node["left"]), *split_kinds(node["right"])]


def test_axis_splits_grow_and_survive_a_resume_from_a_single_leaf(tmp_path):
    train(config("tree.split=axis", generations=1), tmp_path)
    assert treevo.Policy.load(tmp_path / "policies/best.json").tree.num_nodes == 1  # nothing says "axis" yet
    train(load_config(tmp_path / "config.toml", ["budget.generations=12"]), tmp_path, resume=True)
    rows = read_metrics(tmp_path)
    assert any(r["grew"] for r in rows)
    spec = json.loads((tmp_path / "policies/best.json").read_text())
    grown = Trainer(load_config(tmp_path / "config.toml"), tmp_path, resume=True).tree.to_dict()
    assert set(split_kinds(grown)) == {"axis"}
    if split_kinds(spec["tree"]):
        assert spec["version"] == 2 and set(split_kinds(spec["tree"])) == {"axis"}


def test_a_checkpoint_of_the_old_field_names_is_refused_as_from_another_version(tmp_path):
    train(config(generations=2), tmp_path)
    run = RunDir(tmp_path)
    state = run.load_checkpoint()
    state.best = state.best.score  # as TrainState held it before the Candidate records
    run.save_checkpoint(state)
    with pytest.raises(ValueError, match=re.escape(f"{tmp_path / 'checkpoint.pkl'}: not a readable checkpoint")):
        Trainer(load_config(tmp_path / "config.toml", ["budget.generations=4"]), tmp_path, resume=True)


def test_resume_after_a_crash_drops_the_rows_past_the_checkpoint(tmp_path):
    train(config(generations=10), tmp_path)  # checkpoint at generation 10
    with open(tmp_path / "metrics.jsonl", "a") as f:  # a crash after two more rows, mid-line
        f.write(json.dumps({"generation": 10, "best": 0}) + "\n" + '{"generation": 11, "be')
    train(load_config(tmp_path / "config.toml", ["budget.generations=12"]), tmp_path, resume=True)
    assert [r["generation"] for r in read_metrics(tmp_path)] == list(range(12))


def test_process_backend_gives_the_identical_run(tmp_path):
    train(config(generations=6), tmp_path / "serial")
    train(config("evaluation.backend=process", "evaluation.workers=2", generations=6), tmp_path / "process")
    assert strip_time(read_metrics(tmp_path / "serial")) == strip_time(read_metrics(tmp_path / "process"))


def test_target_stops_the_run_after_confirmation(tmp_path):
    summary = train(load_config(CARTPOLE, ["evaluation.backend=serial", "budget.target=150.0"]), tmp_path)
    assert summary.stop_reason == "target"
    assert read_metrics(tmp_path)[-1]["best"] >= 150.0


@pytest.mark.parametrize(("confirm_mean", "confirm_best"), [(True, True), (False, True), (True, False)])
def test_confirmation_keeps_the_better_of_the_best_sample_and_the_optimisers_mean(tmp_path, confirm_mean,
                                                                                 confirm_best):
    run = load_config(CARTPOLE, ["evaluation.backend=serial", "budget.target=150.0", "budget.confirm_episodes=4",
                                 f"budget.confirm_mean={str(confirm_mean).lower()}",
                                 f"budget.confirm_best={str(confirm_best).lower()}"])
    trainer = Trainer(run, tmp_path)
    latest = lambda: trainer.state.space.to_tree(trainer.tree, trainer.state.optimizer.mean[None, :])[0]
    calls = recording(trainer, latest)
    trainer.run_loop()
    confirmations = [(population, episodes.raw_returns.mean(axis=1), mean) for population, seeds, episodes, mean
                     in calls if len(seeds) == 4]  # a generation plays env.episodes = 2
    rows = read_metrics(tmp_path)
    confirmed = [r["confirmed"] for r in rows if "confirmed" in r]
    assert confirmations and len(confirmed) == len(confirmations)
    for (population, scores, mean), score in zip(confirmations, confirmed):
        assert len(population) == confirm_mean + confirm_best and score == scores.max()
        if not confirm_best:  # only the mean plays, and only the mean reaching the target triggers
            np.testing.assert_array_equal(population[0], mean)
    if not confirm_best:
        assert all(r["centre"] >= 150.0 for r in rows if "confirmed" in r)
    population, scores, _ = confirmations[-1]
    saved = treevo.Policy.load(tmp_path / "policies" / "best.json").tree.get_weights()
    np.testing.assert_array_equal(saved, population[int(np.argmax(scores))])  # the winner is the policy kept


def test_the_optimisers_mean_plays_each_generation_and_can_trigger_the_confirmation(tmp_path):
    run = load_config(CARTPOLE, ["evaluation.backend=serial", "budget.target=150.0", "budget.generations=6",
                                 "optimizer.popsize=6"])
    trainer = Trainer(run, tmp_path)
    calls = recording(trainer, lambda: trainer.state.space.to_tree(trainer.tree,
                                                                   trainer.state.optimizer.mean[None, :])[0])
    trainer.run_loop()
    rows = read_metrics(tmp_path)
    generations = [(population, mean, fitness(episodes)) for population, _, episodes, mean in calls
                   if len(population) == 7]  # 6 samples and the mean; confirmations play 2
    assert len(generations) == len(rows) and rows[0]["evaluations"] == 7
    for (population, mean, f), row in zip(generations, rows):
        np.testing.assert_array_equal(population[-1], mean)  # the last row is the optimiser's mean
        assert row["centre"] == f[-1] and row["generation_best"] == f[:-1].max()
    assert all("confirmed" in r for r in rows if r["centre"] >= 150.0)  # a mean on target is confirmed


def test_with_mean_average_the_mean_that_plays_is_a_moving_average_of_the_optimisers_mean(tmp_path):
    decay = 0.75
    run = load_config(CARTPOLE, ["evaluation.backend=serial", "budget.target=1000", "budget.generations=6",
                                 "optimizer.popsize=6", f"budget.mean_average={decay}", "budget.confirm_episodes=2"])
    trainer = Trainer(run, tmp_path)
    latest = lambda: trainer.state.space.to_tree(trainer.tree, trainer.state.optimizer.mean[None, :])[0]
    calls = recording(trainer, latest)
    trainer.run_loop()
    generations = [(population, mean) for population, _, _, mean in calls if len(population) == 7]
    assert len(generations) == 6
    average = None
    for population, mean in generations:
        average = mean if average is None else decay * average + (1 - decay) * mean
        np.testing.assert_allclose(population[-1], average, rtol=0, atol=1e-12)
    assert not np.array_equal(generations[-1][0][-1], generations[-1][1])  # the average lags the latest mean
    # The final confirmation (the target is out of reach) plays the average too, and a resume carries it.
    final = calls[-1][0]
    assert len(final) == 2 and np.array_equal(final[1], generations[-1][0][-1])
    resumed = Trainer(load_config(tmp_path / "config.toml"), tmp_path, resume=True)
    resumed.evaluator.close()
    np.testing.assert_array_equal(resumed.state.mean_average, generations[-1][0][-1])


def test_a_growth_starts_the_mean_average_afresh(tmp_path):
    trainer = Trainer(config("budget.target=1000", "budget.confirm_episodes=2", "budget.mean_average=0.9"), tmp_path)
    try:
        trainer._generation(0.0)
        assert trainer.state.mean_average.shape == (trainer.tree.num_weights,)
        trainer._grow()
        assert trainer.state.mean_average is None
        trainer._generation(0.0)
        assert trainer.state.mean_average.shape == (trainer.tree.num_weights,)
    finally:
        trainer.evaluator.close()


def test_a_staged_confirmation_drops_a_candidate_short_of_the_target_after_each_stage(tmp_path):
    run = load_config(CARTPOLE, ["evaluation.backend=serial", "budget.target=150.0", "budget.confirm_episodes=9",
                                 "budget.confirm_stage=3", "optimizer.popsize=6", "budget.generations=40"])
    trainer = Trainer(run, tmp_path)
    calls = recording(trainer)
    trainer.run_loop()
    confirmations, current = [], None  # each: the candidates' weights and the returns each played
    for population, seeds, episodes, _ in calls:
        if len(seeds) != 3:  # a generation plays env.episodes = 2
            current = None
            continue
        if current is None:
            current = (population.copy(), [[] for _ in population])
            confirmations.append(current)
        candidates, returns = current
        stage = max(len(r) for r in returns) // 3  # after the first, only those on target so far play
        playing = [i for i, r in enumerate(returns) if len(r) == 3 * stage and (not r or np.mean(r) >= 150.0)]
        np.testing.assert_array_equal(population, candidates[playing])
        for i, row in zip(playing, episodes.raw_returns):
            returns[i].extend(row)
    confirmed = [r["confirmed"] for r in read_metrics(tmp_path) if "confirmed" in r]
    assert len(confirmed) == len(confirmations) >= 1
    for (candidates, returns), score in zip(confirmations, confirmed):
        assert all(len(r) in (3, 6, 9) for r in returns)
        longest = max(len(r) for r in returns)
        assert score == max(np.mean(r) for r in returns if len(r) == longest)
    assert any(len(r) < 9 for _, returns in confirmations for r in returns), "some candidate must drop out"
    assert trainer.state.stop_reason == "target" and confirmed[-1] >= 150.0


def test_a_run_stopped_short_of_its_target_ends_with_the_better_of_best_and_mean(tmp_path):
    run = load_config(CARTPOLE, ["evaluation.backend=serial", "budget.target=10000", "budget.generations=4",
                                 "optimizer.popsize=6", "budget.confirm_episodes=3"])
    trainer = Trainer(run, tmp_path)
    calls = recording(trainer)
    trainer.run_loop()
    rows = read_metrics(tmp_path)
    last = [(population, episodes.raw_returns.mean(axis=1)) for population, seeds, episodes, _ in calls
            if len(seeds) == 3][-1]  # a confirmation (a generation plays env.episodes = 2)
    assert [("confirmed" in r) for r in rows] == [False, False, False, True]  # only as it stops
    population, scores = last
    assert len(population) == 2 and rows[-1]["confirmed"] == scores.max()
    saved = treevo.Policy.load(tmp_path / "policies" / "best.json").tree.get_weights()
    np.testing.assert_array_equal(saved, population[int(np.argmax(scores))])


def test_without_a_target_or_with_rwg_nothing_extra_is_played(tmp_path):
    cases = {"no-target": [], "rwg": ["optimizer.kind=rwg", "budget.target=150.0", "budget.confirm_episodes=2"]}
    for name, overrides in cases.items():
        train(config(*overrides, generations=3), tmp_path / name)
        rows = read_metrics(tmp_path / name)
        assert all("centre" not in r for r in rows) and rows[0]["evaluations"] == 6


def test_rwg_runs_and_grows(tmp_path):
    train(config("optimizer.kind=rwg"), tmp_path)
    assert any(r["grew"] for r in read_metrics(tmp_path))


def test_every_individual_of_a_generation_plays_its_seeds_and_each_generation_new_ones(tmp_path):
    trainer = Trainer(config("growth.strategy=none", "seed=3", generations=4), tmp_path)
    calls = recording(trainer)
    trainer.run_loop()
    assert [seeds for _, seeds, _, _ in calls] == [generation_seeds(3, g, 2) for g in range(4)]  # env.episodes = 2
    assert all(len(population) == 6 for population, _, _, _ in calls)  # the whole population, in one call
    assert len({tuple(seeds) for _, seeds, _, _ in calls}) == 4
    assert generation_seeds(3, 0, 2) != generation_seeds(4, 0, 2)
    assert all(0 <= s < 2**31 for s in generation_seeds(0, 5, 3))


@pytest.mark.parametrize("kind, mean", [("ars", []), ("cma", []),
                                        ("ars", ["budget.target=1000", "budget.confirm_episodes=2"])])
def test_a_reward_shift_changes_what_the_optimiser_is_told_and_nothing_else(tmp_path, monkeypatch, kind, mean):
    # with a target the optimiser's mean plays one more row each generation, which is not told
    shifted = [f"optimizer.kind={kind}", "growth.strategy=none", "tree.leaf=linear", *mean]
    trainer = Trainer(config(*shifted, "env.reward_shift=-0.75", generations=4), tmp_path / "shifted")
    calls = recording(trainer)
    told = []
    tell = type(trainer.state.optimizer).tell  # on the class: the checkpoint pickles the instance
    monkeypatch.setattr(type(trainer.state.optimizer), "tell",
                        lambda self, points, f: (told.append(np.array(f)), tell(self, points, f)))
    trainer.run_loop()
    monkeypatch.undo()
    generations = [episodes for rows, _, episodes, _ in calls if len(rows) == 6 + bool(mean)]  # not confirmations
    for episodes, f in zip(generations, told, strict=True):
        np.testing.assert_array_equal(f, fitness(episodes)[:6] - 0.75 * episodes.lengths[:6].mean(axis=1))
    # What the metrics (and the best) see stays the returns.
    rows = read_metrics(tmp_path / "shifted")
    assert [r["generation_best"] for r in rows] == [max(fitness(episodes)[:6]) for episodes in generations]


def test_evaluations_budget(tmp_path):
    summary = train(config("budget.evaluations=20", generations=100), tmp_path)
    assert summary.stop_reason == "evaluations" and summary.evaluations == 24  # whole generations of 6


def test_most_activated_strategy_grows(tmp_path):
    train(config("growth.strategy=most-activated"), tmp_path)
    assert any(r["grew"] for r in read_metrics(tmp_path))


def test_metrics_are_finite_numbers(tmp_path):
    train(config(generations=4), tmp_path)
    for row in read_metrics(tmp_path):
        assert np.isfinite([row["mean"], row["median"], row["worst"], row["sigma"]]).all()


def test_native_env_ids_train_in_cpp_and_give_the_python_paths_run(tmp_path, monkeypatch):
    native = config("env.id=treevo/CartPole-v1", "growth.strategy=most-activated", generations=14)
    trainer = Trainer(native, tmp_path / "native")
    assert isinstance(trainer.evaluator, NativeEvaluator)
    trainer.run_loop()
    monkeypatch.setattr(treevo.evaluation, "runs_natively", lambda settings: False)
    python = Trainer(native, tmp_path / "python")
    assert isinstance(python.evaluator, SerialEvaluator)
    python.run_loop()
    rows = strip_time(read_metrics(tmp_path / "native"))
    assert rows == strip_time(read_metrics(tmp_path / "python"))
    assert any(r["grew"] for r in rows)
    for name in ("policies/best.json", "activations.json"):
        assert json.loads((tmp_path / "native" / name).read_text()) == json.loads(
            (tmp_path / "python" / name).read_text())


def test_the_optimiser_runs_on_one_blas_thread_and_the_setting_is_restored(tmp_path, monkeypatch):
    def blas_threads():
        return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]

    before = blas_threads()
    assert before, "numpy should load a BLAS that threadpoolctl controls"
    trainer = Trainer(config(generations=3), tmp_path)
    optimizer_class = type(trainer.state.optimizer)
    ask, seen = optimizer_class.ask, []
    monkeypatch.setattr(optimizer_class, "ask", lambda self: (seen.append(blas_threads()), ask(self))[1])
    trainer.run_loop()
    assert len(seen) == 3 and all(threads == [1] * len(before) for threads in seen)
    assert blas_threads() == before


def test_a_run_can_start_from_a_saved_policy(tmp_path):
    train(config(), tmp_path / "first")
    grown = tmp_path / "first/policies/nodes-03.json"  # the best of the 3-node stage
    best = treevo.Policy.load(grown)
    trainer = Trainer(config(f"tree.init={grown}", generations=2), tmp_path / "second")
    assert trainer.tree.to_dict() == best.tree.to_dict()
    np.testing.assert_array_equal(trainer.state.optimizer.mean, best.tree.get_weights())  # the search starts there
    trainer.run_loop()
    assert read_metrics(tmp_path / "second")[0]["nodes"] == best.tree.num_nodes


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["env.id=Acrobot-v1"], r"is a policy for CartPole-v1, the config trains on Acrobot-v1"),
        (["tree.leaf=constant"], r"has perceptron leaves, the config says tree.leaf = 'constant'"),
        (["growth.max_nodes=1"], r"has 3 nodes, more than growth.max_nodes = 1"),
    ],
)
def test_a_policy_to_start_from_must_fit_the_config(tmp_path, overrides, message):
    tree = treevo.Tree(4, 2, seed=0)
    tree.add_node(0)
    path = tmp_path / "start.json"
    treevo.Policy(tree, gym.make("CartPole-v1").action_space, env_id="CartPole-v1").save(path)
    with pytest.raises(ConfigError, match=rf"tree.init: {re.escape(str(path))} {message}"):
        Trainer(config(f"tree.init={path}", *overrides), tmp_path / "run")


def test_a_policy_for_other_dimensions_is_rejected(tmp_path):
    path = tmp_path / "lander.json"
    treevo.Policy(treevo.Tree(8, 4, seed=0), gym.spaces.Discrete(4)).save(path)  # no env id: only the sizes tell
    with pytest.raises(ConfigError, match="has a tree of 8 inputs and 4 outputs, env.id = 'CartPole-v1' needs 4 and 2"):
        Trainer(config(f"tree.init={path}"), tmp_path / "run")
    with pytest.raises(ValueError, match="missing.json: cannot read the policy file"):
        Trainer(config(f"tree.init={tmp_path / 'missing.json'}"), tmp_path / "run2")


def test_a_failed_resume_leaves_the_run_folder_as_it_was(tmp_path):
    train(config(generations=4), tmp_path)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    wrong_env = load_config(tmp_path / "config.toml", ["env.id=treevo/Acrobot-v1"])
    with pytest.raises(ConfigError, match=r"the run has a tree of 4 inputs and 2 outputs, env.id = 'treevo/Acrobot-v1'"):
        train(wrong_env, tmp_path, resume=True)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before
    summary = train(load_config(tmp_path / "config.toml", ["budget.generations=5"]), tmp_path, resume=True)
    assert summary.generations == 5


@pytest.mark.parametrize("generations", [4, 2])
def test_a_resumed_run_never_passes_its_budget(tmp_path, generations):
    train(config(generations=4), tmp_path)
    rows = read_metrics(tmp_path)
    summary = train(load_config(tmp_path / "config.toml", [f"budget.generations={generations}"]), tmp_path,
                    resume=True)
    assert summary.generations == 4 and summary.stop_reason == "generations"
    assert read_metrics(tmp_path) == rows


def test_every_step_counts_confirmation_and_profiles_included(tmp_path):
    run = config("growth.strategy=most-activated", "env.max_steps=500", "budget.target=480",
                 "optimizer.x0_range=[-0.1, 0.1]", "budget.confirm_episodes=3", generations=30)
    trainer = Trainer(run, tmp_path)
    played = []
    for method in ("evaluate", "profile"):
        original = getattr(trainer.evaluator, method)
        def counted(*args, _original=original):
            episodes = _original(*args)
            played.append(episodes.steps)
            return episodes
        setattr(trainer.evaluator, method, counted)
    summary = trainer.run_loop()
    rows = read_metrics(tmp_path)
    assert any(r["grew"] for r in rows) and any("confirmed" in r for r in rows)
    # Every episode counted once: the search's in env steps (what a resume continues from), the stop's profile
    # beside them.
    assert rows[-1]["env_steps"] == summary.env_steps == trainer.state.env_steps
    assert rows[-1]["profile_steps"] == summary.profile_steps > 0
    assert summary.env_steps + summary.profile_steps == sum(played)


def test_an_initial_tree_of_several_nodes_has_random_weights_in_the_start_range(tmp_path):
    trainer = Trainer(config("tree.nodes=5", "growth.strategy=none", "optimizer.x0_range=[-0.5, 0.5]"), tmp_path)
    try:
        tree = trainer.tree
        assert tree.num_nodes == 5
        weights = tree.get_weights()
        assert np.all(np.abs(weights) <= 0.5) and np.unique(weights).size == weights.size  # no copied twin
        assert np.array_equal(trainer.state.optimizer.mean, weights)
    finally:
        trainer.evaluator.close()
    again = Trainer(config("tree.nodes=5", "growth.strategy=none", "optimizer.x0_range=[-0.5, 0.5]"),
                    tmp_path / "again")
    other = Trainer(config("tree.nodes=5", "growth.strategy=none", "seed=1"), tmp_path / "other")
    try:
        assert again.tree.to_dict() == tree.to_dict()
        assert other.tree.to_dict() != tree.to_dict()
    finally:
        again.evaluator.close()
        other.evaluator.close()


@pytest.mark.parametrize("overrides, message", [
    (["tree.nodes=9", "growth.max_nodes=7"], "tree.nodes: expected at most growth.max_nodes = 7, got 9"),
    (["tree.nodes=4"], "tree.nodes: expected an odd integer >= 1, got 4"),
    (["tree.nodes=3", "tree.init=policy.json"], "tree.nodes: a tree.init policy brings its own tree"),
])
def test_an_initial_tree_size_that_cannot_be_is_a_config_error(overrides, message):
    with pytest.raises(ConfigError, match=re.escape(message)):
        config(*overrides)


@pytest.mark.parametrize("overrides, why", [
    ([], "got tree.init is empty"),
    (["tree.init=policy.json", "growth.strategy=random"], "got growth.strategy = 'random'"),
])
def test_keeping_zeros_needs_a_policy_that_does_not_grow(overrides, why):
    with pytest.raises(ConfigError, match=re.escape("tree.keep_zeros: keeps the zeros of a tree.init policy that "
                                                    f"does not grow; expected tree.init and growth.strategy = "
                                                    f'"none", {why}')):
        config(*overrides, "tree.keep_zeros=true")


@pytest.mark.parametrize("overrides, why", [
    (["budget.confirm_mean=false"], "got budget.confirm_mean = false"),
    (["optimizer.kind=rwg"], "rwg has no mean"),
])
def test_a_confirmation_without_the_best_sample_needs_the_optimisers_mean(overrides, why):
    with pytest.raises(ConfigError, match=re.escape(f"budget.confirm_best: false leaves the confirmation only the "
                                                    f"optimiser's mean; expected budget.confirm_mean = true and an "
                                                    f"optimizer with a mean, {why}")):
        config("budget.confirm_best=false", *overrides)

