"""Episodes, seeds and evaluation backends."""

import contextlib
import multiprocessing
import signal
import weakref

import failing_env
import gymnasium as gym
import numpy as np
import pytest

import treevo
from treevo import _core, seeds
from treevo.envs import (OBSERVATION_NAMES, episode_limit, make_env, replayed_episode, run_episode,
                         shaping_for, trajectories)
from treevo.evaluation import NativeEvaluator, ProcessEvaluator, SerialEvaluator, make_evaluator, runs_natively
from treevo.held_out import evaluate_policy
from treevo.runner import EpisodeSettings, EvaluationError, fitness
from treevo.seeds import generation_seeds

SETTINGS = EpisodeSettings("CartPole-v1", 200)


def test_episode_limit_never_exceeds_the_registered_limit():
    env = make_env("CartPole-v1")
    assert episode_limit(env, 10_000) == 500 and episode_limit(env, 50) == 50


def test_run_episode_matches_a_plain_gymnasium_loop():
    env = make_env("CartPole-v1")
    tree = treevo.Tree(4, 2, seed=3)
    policy = treevo.Policy(tree, env.action_space)
    episode = run_episode(env, policy, seed=11, max_steps=500)
    reference = gym.make("CartPole-v1")
    obs, _ = reference.reset(seed=11)
    total, steps, done = 0.0, 0, False
    while not done:
        obs, reward, terminated, truncated, _ = reference.step(policy.act(obs))
        total, steps, done = total + reward, steps + 1, terminated or truncated
    assert (episode.ret, episode.steps) == (total, steps)


class RecordingEnv(gym.Env):
    """Notes whether each action is the very array of the step before; ends after 30 steps."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (3,))
    action_space = gym.spaces.Box(-2.0, 2.0, (2,))

    def __init__(self):
        self.same_array, self.previous, self.steps = [], None, 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.steps = 0
        return self.np_random.uniform(-1, 1, 3).astype(np.float32), {}

    def step(self, action):
        self.same_array.append(self.previous is not None and self.previous() is action)
        self.previous = weakref.ref(action)  # weak: holding it would make the policy allocate a fresh one
        self.steps += 1
        return self.np_random.uniform(-1, 1, 3).astype(np.float32), float(action[0]), self.steps == 30, False, {}


def test_run_episode_gives_box_envs_one_action_array_throughout():
    env = RecordingEnv()
    tree = treevo.Tree(3, 2, seed=1)
    tree.add_node(0)
    episode = run_episode(env, treevo.Policy(tree, env.action_space), seed=4, max_steps=100)
    assert episode.steps == 30
    assert env.same_array == [False] + [True] * 29  # one array for the whole episode: no allocation per step


class Float32RewardEnv(RecordingEnv):
    """Rewards as numpy float32 scalars, as some envs give them."""

    def step(self, action):
        obs, _, terminated, truncated, info = super().step(action)
        return obs, np.float32(0.1), terminated, truncated, info


def test_run_episode_sums_rewards_in_double_whatever_their_type():
    env = Float32RewardEnv()
    episode = run_episode(env, treevo.Policy(treevo.Tree(3, 2, seed=0), env.action_space), seed=0, max_steps=100)
    in_double = 0.0
    for _ in range(30):
        in_double += float(np.float32(0.1))
    assert episode.raw_return == episode.ret == in_double
    in_float32 = 0.0
    for _ in range(30):
        in_float32 += np.float32(0.1)  # numpy 2 keeps this sum in float32
    assert in_float32 != in_double


def test_run_episode_calls_the_shaping_and_step_hooks_once_per_step():
    env = RecordingEnv()
    calls, cores = [], []

    def shaping(reward, terminated, obs):
        calls.append((reward, terminated, obs.shape))
        return 2.0 * reward

    episode = run_episode(env, treevo.Policy(treevo.Tree(3, 2, seed=5), env.action_space), seed=1, max_steps=20,
                          shaping=shaping, on_step=cores.append)
    assert episode.steps == 20 and len(calls) == 20 and cores == [env] * 20  # cut off at max_steps
    assert episode.ret == sum(2.0 * r for r, _, _ in calls) and episode.raw_return == sum(r for r, _, _ in calls)
    assert calls[-1][1] is False and calls[0][2] == (3,)


@pytest.mark.parametrize("name", ["clip", "bipedal"])
def test_a_named_shaping_shapes_in_the_step_loop_as_its_hook_does(name):
    env = gym.make("BipedalWalker-v3")  # rewards past [-1, 1] and a fall's -100 within 300 steps
    policy = treevo.Policy(treevo.Tree(24, 4, leaf="linear", seed=0), env.action_space)  # falls at step 98
    named = _core.RewardShaping(name)
    in_loop = run_episode(env, policy, seed=2, max_steps=300, shaping=named)
    called = run_episode(env, policy, seed=2, max_steps=300, shaping=lambda r, t, o: named(r, t, o))
    assert in_loop == called and in_loop.ret != in_loop.raw_return
    with pytest.raises(ValueError, match='unknown shaping "sparse"'):
        _core.RewardShaping("sparse")


class BrokenEnv(RecordingEnv):
    def step(self, action):
        return super().step(action)[:4]  # the old Gym API: no info


def test_a_step_that_does_not_return_five_values_is_a_clear_error():
    env = BrokenEnv()
    with pytest.raises(TypeError, match=r"env.step must return \(observation, reward, terminated, truncated, "
                                        r"info\), got \(array"):
        run_episode(env, treevo.Policy(treevo.Tree(3, 2, seed=0), env.action_space), seed=0, max_steps=5)


def test_bipedal_shaping_removes_only_the_fall_penalty():
    shaping = shaping_for("bipedal")
    assert shaping(-100.0, True, np.zeros(24)) == 0.0 and shaping(0.25, False, np.zeros(24)) == 0.25
    assert shaping_for("none") is None
    with pytest.raises(ValueError, match="unknown shaping"):
        shaping_for("sparse")


def test_serial_and_process_backends_agree(population):
    tree = treevo.Tree(4, 2, seed=0)
    pop, seeds = population(tree, 7), generation_seeds(0, 0, 2)
    serial = SerialEvaluator(SETTINGS)
    serial.set_tree(tree)
    expected = serial.evaluate(pop, seeds)
    pool = ProcessEvaluator(SETTINGS, workers=2)
    try:
        pool.set_tree(tree)
        got = pool.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.returns, expected.returns)
        np.testing.assert_array_equal(got.lengths, expected.lengths)
        tree.add_node(1)  # a new structure reaches the workers
        serial.set_tree(tree)
        pool.set_tree(tree)
        pop = population(tree, 4, seed=1)
        np.testing.assert_array_equal(pool.evaluate(pop, seeds).returns, serial.evaluate(pop, seeds).returns)
    finally:
        pool.close()


def test_a_dead_worker_is_replaced_and_its_work_redone(population):
    tree = treevo.Tree(4, 2, seed=0)
    pop, seeds = population(tree, 6), generation_seeds(0, 1, 2)
    pool = ProcessEvaluator(SETTINGS, workers=2)
    try:
        pool.set_tree(tree)
        expected = pool.evaluate(pop, seeds)
        worker = multiprocessing.active_children()[0]  # the pool's workers are this process's children
        worker.kill()
        worker.join()
        got = pool.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.returns, expected.returns)
        assert pool.restarts == 1
    finally:
        pool.close()


def test_workers_are_spawned_ignoring_ctrl_c_and_the_parents_handler_comes_back(monkeypatch, population):
    # A worker still importing when Ctrl-C reaches the process group must not print a
    # traceback: it ignores SIGINT from birth because the parent ignores it while spawning.
    spawn = multiprocessing.get_context("spawn").Process
    original, seen = spawn.start, []
    def start(self):
        seen.append(signal.getsignal(signal.SIGINT))
        return original(self)
    monkeypatch.setattr(spawn, "start", start)
    handler = signal.getsignal(signal.SIGINT)
    tree = treevo.Tree(4, 2, seed=0)
    pool = ProcessEvaluator(SETTINGS, workers=2)
    try:
        pool.set_tree(tree)
        pool.evaluate(population(tree, 6), generation_seeds(0, 1, 2))
    finally:
        pool.close()
    assert len(seen) == 2 and all(h is signal.SIG_IGN for h in seen), seen
    assert signal.getsignal(signal.SIGINT) is handler


def test_unknown_backend_and_env_are_clear_errors():
    with pytest.raises(ValueError, match="unknown evaluation backend 'gpu'"):
        make_evaluator("gpu", SETTINGS)
    with pytest.raises(ValueError, match=r"workers: expected at least 0 \(0: one per core\), got -1"):
        make_evaluator("process", SETTINGS, -1)
    with pytest.raises(ValueError, match="cannot make environment 'Nope-v0'"):
        make_env("Nope-v0")


@pytest.mark.parametrize("env_id,shaping", [("treevo/CartPole-v1", "none"), ("treevo/Pendulum-v1", "none"),
                                            ("treevo/MountainCarContinuous-v0", "none"), ("treevo/Pendulum-v1", "clip"),
                                            ("treevo/BipedalWalker-v3", "bipedal")])
def test_native_evaluator_equals_the_step_by_step_python_path(env_id, shaping, population):
    settings = EpisodeSettings(env_id, 150, shaping)
    env = make_env(env_id)
    space = env.action_space
    tree = treevo.Tree(env.observation_space.shape[0], int(space.n) if hasattr(space, "n") else space.shape[0],
                       seed=2)
    tree.add_node(3)
    tree.add_node(4)
    pop, seeds = population(tree, 6, seed=5), generation_seeds(1, 0, 3)
    serial, native = SerialEvaluator(settings), NativeEvaluator(settings, threads=2)
    for evaluator in (serial, native):
        evaluator.set_tree(tree)
    expected, got = serial.evaluate(pop, seeds), native.evaluate(pop, seeds)
    np.testing.assert_array_equal(got.returns, expected.returns)
    np.testing.assert_array_equal(got.lengths, expected.lengths)
    np.testing.assert_array_equal(got.raw_returns, expected.raw_returns)
    assert len(set(fitness(got))) > 1, "the individuals must differ for the comparison to mean anything"
    if shaping == "clip":  # Pendulum's rewards reach -16 a step: clipping changes every return
        assert (got.returns > got.raw_returns).all() and (got.returns >= -got.lengths).all()
    if shaping == "bipedal":  # a fall's -100 counts 0, and nothing else changes
        fell = got.lengths < 150
        assert fell.any() and (~fell).any(), "both kinds of episode must be there to tell them apart"
        np.testing.assert_allclose((got.returns - got.raw_returns)[fell], 100.0, rtol=0, atol=1e-9)
        np.testing.assert_array_equal(got.returns[~fell], got.raw_returns[~fell])
    # A profile plays the tree's own weights: the same episodes on both paths.
    expected, got = serial.profile(tree, seeds), native.profile(tree, seeds)
    for field in ("returns", "lengths", "raw_returns"):
        np.testing.assert_array_equal(getattr(got, field), getattr(expected, field), err_msg=field)


@pytest.mark.parametrize("env_id", ["CartPole-v1", "treevo/CartPole-v1"])
def test_every_backend_profiles_the_same_activations(env_id):
    settings = EpisodeSettings(env_id, 150)
    tree = treevo.Tree(4, 2, seed=2)
    tree.add_node(3)
    tree.add_node(4)
    seeds = generation_seeds(1, 0, 3)
    profiles = {}
    for backend in ("serial", "process"):
        evaluator = make_evaluator(backend, settings, workers=2)
        try:
            evaluator.set_tree(tree)
            tree.reset_activation_counts()
            played = evaluator.profile(tree, seeds)
            profiles[backend] = (tree.activation_counts().tolist(), played.returns.tolist(), played.lengths.tolist())
            # The episodes a profile plays are the ones an evaluation plays.
            np.testing.assert_array_equal(played.returns, evaluator.evaluate(tree.get_weights()[None, :], seeds).returns)
        finally:
            evaluator.close()
    assert profiles["serial"] == profiles["process"]
    counts = profiles["serial"][0]
    assert counts[0] == sum(profiles["serial"][2][0])  # the root decides every step
    assert 0 < max(counts[1:]) < counts[0]


def test_fitness_is_the_mean_return_over_the_seeds():
    from treevo.runner import Episodes

    returns = np.array([[1.0, 2.0, 6.0], [0.0, -3.0, 0.0]])
    episodes = Episodes(returns, np.ones((2, 3), dtype=np.int64), returns)
    np.testing.assert_array_equal(fitness(episodes), [3.0, -1.0])
    assert episodes.steps == 6


def test_make_evaluator_runs_treevo_ids_natively_whatever_the_shaping():
    for backend in ("serial", "process"):
        assert isinstance(make_evaluator(backend, EpisodeSettings("treevo/CartPole-v1", 100)), NativeEvaluator)
    assert make_evaluator("serial", EpisodeSettings("treevo/CartPole-v1", 100)).threads == 1
    for shaping in ("clip", "bipedal"):  # C++ shapes rewards itself
        assert isinstance(make_evaluator("serial", EpisodeSettings("treevo/CartPole-v1", 100, shaping)),
                          NativeEvaluator)
    assert not runs_natively(EpisodeSettings("CartPole-v1", 100))  # Gymnasium's own env stays Gymnasium's
    with pytest.raises(ValueError, match="cannot run natively"):
        NativeEvaluator(SETTINGS)


def test_a_worker_that_cannot_build_its_env_reports_why():
    pool = ProcessEvaluator(EpisodeSettings("Nope-v0", 10), workers=1)
    try:
        pool.set_tree(treevo.Tree(4, 2, seed=0))
        with pytest.raises(RuntimeError, match=r"could not set up 'Nope-v0': ValueError: cannot make environment"):
            pool.evaluate(np.zeros((1, 20)), [1])
    finally:
        pool.close()


FAILING = EpisodeSettings(failing_env.ENV_ID, 200)


@pytest.fixture
def failing_case(population):
    tree = treevo.Tree(4, 2, seed=0)
    return tree, population(tree, 5), generation_seeds(0, 3, 3)


@contextlib.contextmanager
def failing_pool(tree):
    """Two workers on the failing env (set its variables first: the workers inherit them at start)."""
    pool = ProcessEvaluator(FAILING, workers=2)
    try:
        pool.set_tree(tree)
        yield pool
    finally:
        pool.close()


def test_a_worker_killed_mid_episode_is_replaced_and_the_generation_is_the_same(monkeypatch, tmp_path, failing_case):
    tree, pop, seeds = failing_case
    serial = SerialEvaluator(EpisodeSettings("CartPole-v1", 200))  # the same episodes, without the failure
    serial.set_tree(tree)
    monkeypatch.setenv(failing_env.KILL_SEED, str(seeds[1]))
    monkeypatch.setenv(failing_env.KILL_ONCE_MARKER, str(tmp_path / "killed"))
    with failing_pool(tree) as pool:
        got = pool.evaluate(pop, seeds)
        assert (tmp_path / "killed").exists() and pool.restarts == 1
        expected = serial.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.returns, expected.returns)
        np.testing.assert_array_equal(got.lengths, expected.lengths)
        np.testing.assert_array_equal(pool.evaluate(pop, seeds).returns, expected.returns)  # the pool goes on


def test_an_episode_that_keeps_killing_workers_is_reported(monkeypatch, failing_case):
    tree, pop, seeds = failing_case
    monkeypatch.setenv(failing_env.KILL_SEED, str(seeds[2]))  # every time: no marker
    with failing_pool(tree) as pool, pytest.raises(
            EvaluationError, match=rf"individual 0 on seed {seeds[2]} took down 3 workers in a row"):
        pool.evaluate(pop, seeds)


def test_an_episode_that_raises_is_reported_with_the_workers_traceback(monkeypatch, failing_case):
    tree, pop, seeds = failing_case
    monkeypatch.setenv(failing_env.RAISE_SEED, str(seeds[0]))
    with failing_pool(tree) as pool:
        with pytest.raises(EvaluationError, match=rf"(?s)individual \d on seed {seeds[0]} raised:.*Traceback.*"
                                                  rf"seed {seeds[0]} is cursed"):
            pool.evaluate(pop, seeds)
        serial = SerialEvaluator(EpisodeSettings("CartPole-v1", 200))
        serial.set_tree(tree)
        np.testing.assert_array_equal(pool.evaluate(pop, seeds[1:]).returns,  # the pool is still whole
                                      serial.evaluate(pop, seeds[1:]).returns)
        assert pool.restarts == 0


@pytest.mark.parametrize("env_id", sorted(OBSERVATION_NAMES))
def test_observation_names_fit_their_envs(env_id):
    names = OBSERVATION_NAMES[env_id]
    assert len(names) == make_env(env_id).observation_space.shape[0] and len(set(names)) == len(names)


def test_held_out_evaluation_of_a_native_id_equals_the_step_by_step_episodes():
    env_id = "treevo/Pendulum-v1"
    tree = treevo.Tree(3, 1, seed=6)
    tree.add_node(1)
    policy = treevo.Policy(tree, make_env(env_id).action_space, env_id=env_id)
    report = evaluate_policy(policy, episodes=4, seed=2, max_steps=120)
    env = make_env(env_id)
    played = [run_episode(env, policy, s, 120) for s in seeds.held_out(2, 4)]
    np.testing.assert_array_equal(report.returns, [e.raw_return for e in played])
    np.testing.assert_array_equal(report.lengths, [e.steps for e in played])
    assert len(set(report.returns)) == 4


@pytest.mark.parametrize("env_id", ["CartPole-v1", "treevo/CartPole-v1"])
def test_evaluate_scores_a_policy_as_its_episodes_play_on_every_backend(env_id):
    tree = treevo.Tree(4, 2, seed=3)
    tree.add_node(0)
    env = make_env(env_id)
    policy, on = treevo.Policy(tree, env.action_space, env_id=env_id), generation_seeds(2, 0, 6)
    played = [run_episode(env, policy, s, 500) for s in on]
    assert len({e.steps for e in played}) > 1
    for workers in (1, 2):  # 1: this process (serial), 2: a pool; natively for treevo/ either way
        got = treevo.evaluate(policy, on, workers=workers)
        np.testing.assert_array_equal(got.returns, [e.ret for e in played])
        np.testing.assert_array_equal(got.lengths, [e.steps for e in played])
    short = treevo.evaluate(treevo.Policy(tree, env.action_space), on[:2], env_id=env_id, max_steps=7)
    np.testing.assert_array_equal(short.lengths, [min(7, e.steps) for e in played[:2]])
    with pytest.raises(ValueError, match="cannot make environment 'Nope-v0'"):
        treevo.evaluate(policy, on, env_id="Nope-v0", workers=2)


@pytest.mark.parametrize("env_id", ["CartPole-v1", "treevo/CartPole-v1"])
def test_every_backend_plays_the_trajectories_this_process_plays(env_id):
    tree = treevo.Tree(4, 2, seed=3)
    tree.add_node(0)
    seeds = generation_seeds(2, 0, 9)
    env = make_env(env_id)
    expected = trajectories(env, treevo.Policy(tree, env.action_space), seeds, 150)
    assert len({len(states) for states, _ in expected}) > 1  # episodes of different lengths, in seed order
    for backend in ("serial", "process"):
        evaluator = make_evaluator(backend, EpisodeSettings(env_id, 150), workers=2)
        try:
            got = evaluator.trajectories(tree, seeds)
        finally:
            evaluator.close()
        assert [e for _, e in got] == [e for _, e in expected], backend
        for (states, _), (want, _) in zip(got, expected):
            np.testing.assert_array_equal(np.asarray(states), np.asarray(want), err_msg=backend)


@pytest.mark.parametrize("env_id", ["CartPole-v1", "treevo/CartPole-v1"])
def test_every_backend_replays_the_branches_this_process_replays(env_id):
    tree = treevo.Tree(4, 2, seed=3)
    tree.add_node(0)
    env = make_env(env_id)
    policy, seed = treevo.Policy(tree, env.action_space), generation_seeds(2, 0, 1)[0]
    trajectory = []
    episode = run_episode(env, policy, seed, 150, trajectory=trajectory)
    act = policy.actor()
    taken = [act(x) for x in trajectory]
    branches = [(t, 1 - taken[t]) for t in range(len(taken))] + [(len(taken) - 1, taken[-1])]
    expected = [replayed_episode(env, policy, seed, [*taken[:t], b], 150) for t, b in branches]
    assert expected[-1] == episode  # the policy's own action at the end: its own episode
    assert len({e.steps for e in expected}) > 1  # other actions, other episodes
    for backend in ("serial", "process"):
        evaluator = make_evaluator(backend, EpisodeSettings(env_id, 150), workers=2)
        try:
            assert evaluator.replays(tree, seed, taken, branches) == expected, backend
        finally:
            evaluator.close()


def test_replays_that_raise_or_kill_a_worker_are_reported_or_replayed(monkeypatch, tmp_path, failing_case):
    tree, _, seeds = failing_case
    branches = [(0, 0), (0, 1), (1, 0)]
    env, actions = make_env("CartPole-v1"), [1]
    policy = treevo.Policy(tree, env.action_space)
    expected = [replayed_episode(env, policy, seeds[1], [*actions[:t], b], 200) for t, b in branches]
    monkeypatch.setenv(failing_env.KILL_SEED, str(seeds[1]))
    monkeypatch.setenv(failing_env.KILL_ONCE_MARKER, str(tmp_path / "killed"))
    with failing_pool(tree) as pool:
        assert pool.replays(tree, seeds[1], actions, branches) == expected
        assert (tmp_path / "killed").exists() and pool.restarts == 1
    monkeypatch.delenv(failing_env.KILL_SEED)
    monkeypatch.setenv(failing_env.RAISE_SEED, str(seeds[1]))
    raised = rf"(?s)^{FAILING.env_id}: the episode on seed {seeds[1]} with action 0 at step 0 raised:.*is cursed"
    with failing_pool(tree) as pool, pytest.raises(EvaluationError, match=raised):
        pool.replays(tree, seeds[1], actions, branches)
    with pytest.raises(EvaluationError, match=raised):
        SerialEvaluator(FAILING).replays(tree, seeds[1], actions, branches)


def test_a_worker_that_cannot_build_its_env_says_why_for_trajectories_too():
    pool = ProcessEvaluator(EpisodeSettings("Nope-v0", 10), workers=1)
    try:
        with pytest.raises(EvaluationError, match=r"^the worker could not set up 'Nope-v0': ValueError"):
            pool.trajectories(treevo.Tree(4, 2, seed=0), [1])
    finally:
        pool.close()


def test_a_worker_killed_during_trajectories_is_replaced_and_they_are_the_same(monkeypatch, tmp_path, failing_case):
    tree, _, seeds = failing_case
    env = make_env("CartPole-v1")
    expected = trajectories(env, treevo.Policy(tree, env.action_space), seeds, 200)
    monkeypatch.setenv(failing_env.KILL_SEED, str(seeds[1]))
    monkeypatch.setenv(failing_env.KILL_ONCE_MARKER, str(tmp_path / "killed"))
    with failing_pool(tree) as pool:
        got = pool.trajectories(tree, seeds)
        assert (tmp_path / "killed").exists() and pool.restarts == 1
    assert [e for _, e in got] == [e for _, e in expected]


def test_trajectories_that_raise_or_keep_killing_workers_are_reported(monkeypatch, failing_case):
    tree, _, seeds = failing_case
    monkeypatch.setenv(failing_env.RAISE_SEED, str(seeds[1]))
    raised = rf"(?s)^{FAILING.env_id}: the episode on seed {seeds[1]} raised:.*Traceback.*seed {seeds[1]} is cursed"
    with failing_pool(tree) as pool:
        with pytest.raises(EvaluationError, match=raised):
            pool.trajectories(tree, seeds)
        assert pool.restarts == 0
        assert len(pool.trajectories(tree, [seeds[0], seeds[2]])) == 2  # the pool is still whole
    with pytest.raises(EvaluationError, match=raised):
        SerialEvaluator(FAILING).trajectories(tree, seeds)
    monkeypatch.delenv(failing_env.RAISE_SEED)
    monkeypatch.setenv(failing_env.KILL_SEED, str(seeds[2]))  # every time: no marker
    with failing_pool(tree) as pool, pytest.raises(EvaluationError, match=r"took down 3 workers in a row"):
        pool.trajectories(tree, seeds)


def test_the_readmes_held_out_score_is_treevo_evals():
    # README.md's Python example: treevo.evaluate on treevo.held_out_seeds scores what `treevo eval` reports.
    policy = treevo.Policy.load("results/lunar_lander/perceptron_leaf/policy.json")
    report = evaluate_policy(policy, episodes=4, seed=3)
    played = treevo.evaluate(policy, treevo.held_out_seeds(3, 4), workers=2)
    np.testing.assert_array_equal(played.returns, report.returns)
    np.testing.assert_array_equal(played.lengths, report.lengths)
