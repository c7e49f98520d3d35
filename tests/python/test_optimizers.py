"""Tests for treevo.optimizers: CMA-ES and random weight guessing, seeding, checkpoints, growth."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from treevo.optimizers import (
    CMAOptimizer,
    Optimizer,
    make_optimizer,
    warm_start,
)

TARGET = np.array([0.5, -0.3, 0.2, 0.8, -0.6])

# Realistic growth maps for an old tree with 5 weights (docs/design.md, "Growth: `add_node`"):
GROWTH_MAPS = {
    # a leaf with 5 weights copied (no split weights, just the duplication pattern)
    "copy": [0, 1, 2, 3, 4, 0, 1, 2, 3, 4],
    # the root leaf grows: a fresh split (3 weights) first in pre-order, then L and L'
    "root": [-1, -1, -1, 0, 1, 2, 3, 4, 0, 1, 2, 3, 4],
    # root split (0, 1), left leaf (2), right leaf (3, 4); the left leaf grows, the new
    # internal node copies its parent's split: split, P's split, L, L', right leaf
    "inner": [0, 1, 0, 1, 2, 2, 3, 4],
}


def quadratic(X: np.ndarray, target: np.ndarray = TARGET) -> np.ndarray:
    """Fitness to maximise: -||x - target||^2 for each row."""
    return -np.sum((X - target) ** 2, axis=1)


def ill_conditioned(X: np.ndarray) -> np.ndarray:
    """A rotated, elongated quadratic in 5-D, so that CMA learns correlations."""
    rng = np.random.default_rng(42)
    Q, _ = np.linalg.qr(rng.standard_normal((5, 5)))
    H = Q @ np.diag([1.0, 3.0, 10.0, 30.0, 100.0]) @ Q.T
    d = X - TARGET
    return -np.einsum("ij,jk,ik->i", d, H, d)


def run(opt: Optimizer, generations: int, fitness=quadratic) -> list[np.ndarray]:
    """Run ask/tell; return what was asked."""
    asked = []
    for _ in range(generations):
        X = opt.ask()
        asked.append(X)
        opt.tell(X, fitness(X[:, : len(TARGET)]))  # grown coordinates beyond the first 5 are ignored
    return asked


def trained_cma(seed: int = 1, popsize: int = 20, generations: int = 25, **kwargs) -> CMAOptimizer:
    opt = make_optimizer("cma", np.zeros(5), popsize, 0.3, (-1.0, 1.0), seed, **kwargs)
    run(opt, generations, ill_conditioned)
    return opt


def kept_copy_fresh(growth_map: list[int]) -> tuple[list[int], list[int], list[int]]:
    seen: set[int] = set()
    kept, copies, fresh = [], [], []
    for i, s in enumerate(growth_map):
        if s < 0:
            fresh.append(i)
        elif s in seen:
            copies.append(i)
        else:
            seen.add(s)
            kept.append(i)
    return kept, copies, fresh


def new_weights_for(opt: Optimizer, growth_map: list[int]) -> np.ndarray:
    g = np.asarray(growth_map)
    fresh_values = np.linspace(-0.9, 0.9, g.size)  # what a tree would put in fresh slots
    return np.where(g >= 0, opt.mean[np.maximum(g, 0)], fresh_values)


# ----------------------------------------------------------------------------- optimising


def test_cma_improves_and_reaches_the_target():
    opt = make_optimizer("cma", np.zeros(5), 10, 0.3, (-1.0, 1.0), seed=3)
    assert isinstance(opt, Optimizer)
    first = quadratic(opt.mean[None])[0]
    run(opt, 150)
    assert quadratic(opt.mean[None])[0] > first
    np.testing.assert_allclose(opt.mean, TARGET, atol=1e-6)
    assert opt.generation == 150
    assert opt.dim == 5 and opt.sigma > 0


def test_cma_keeps_optimising_after_warm_growth():
    """After growth the copies can diverge: a target that needs them to differ is reached."""
    opt = make_optimizer("cma", np.zeros(5), 10, 0.3, (-1.0, 1.0), seed=5)
    run(opt, 40)
    g = GROWTH_MAPS["copy"]
    opt.grow(np.array(g), new_weights_for(opt, g))
    target = np.concatenate([TARGET, -TARGET])

    def grown(X):
        return -np.sum((X - target) ** 2, axis=1)

    for _ in range(250):
        X = opt.ask()
        opt.tell(X, grown(X))
    np.testing.assert_allclose(opt.mean, target, atol=1e-4)


def test_rwg_samples_in_range_and_tracks_the_best():
    opt = make_optimizer("rwg", np.zeros(5), 7, 0.3, (-2.0, 1.0), seed=0)
    assert isinstance(opt, Optimizer)
    np.testing.assert_array_equal(opt.mean, np.zeros(5))  # x0 before any tell
    assert opt.sigma == 1.5
    best, best_x = -np.inf, None
    for _ in range(20):
        X = opt.ask()
        assert X.shape == (7, 5) and X.dtype == np.float64
        assert np.all(X >= -2.0) and np.all(X < 1.0)
        f = quadratic(X)
        opt.tell(X, f)
        if f.max() > best:
            best, best_x = f.max(), X[np.argmax(f)]
    assert opt.best_fitness == best
    np.testing.assert_array_equal(opt.mean, best_x)
    assert opt.best_fitness == best and opt.generation == 20


def test_rwg_grow_changes_dimension_and_resets_best():
    opt = make_optimizer("rwg", np.zeros(5), 4, 0.3, (-1.0, 1.0), seed=0)
    run(opt, 3)
    g = GROWTH_MAPS["root"]
    w = new_weights_for(opt, g)
    opt.grow(np.array(g), w)
    assert opt.dim == len(g)
    np.testing.assert_array_equal(opt.mean, w)
    assert opt.best_fitness == -np.inf
    assert opt.ask().shape == (4, len(g))


# ----------------------------------------------------------------------------- seeding


@pytest.mark.parametrize("kind,growth_cma", [("cma", "warm"), ("cma", "reset"), ("ars", "warm"), ("rwg", "warm")])
def test_same_seed_same_run_whatever_np_random_does(kind, growth_cma):
    a = make_optimizer(kind, np.zeros(5), 6, 0.3, (-1.0, 1.0), seed=11, growth_cma=growth_cma)
    b = make_optimizer(kind, np.zeros(5), 6, 0.3, (-1.0, 1.0), seed=11, growth_cma=growth_cma)
    for generation in range(30):
        if generation == 15:
            g = np.array(GROWTH_MAPS["root"])
            a.grow(g, new_weights_for(a, g))
            b.grow(g, new_weights_for(b, g))
        np.random.seed(generation)  # someone else using the global generator
        np.random.standard_normal(100)
        Xa, Xb = a.ask(), b.ask()
        np.testing.assert_array_equal(Xa, Xb)
        a.tell(Xa, quadratic(Xa[:, :5]))
        b.tell(Xb, quadratic(Xb[:, :5]))
    np.testing.assert_array_equal(a.mean, b.mean)
    other = make_optimizer(kind, np.zeros(5), 6, 0.3, (-1.0, 1.0), seed=12, growth_cma=growth_cma)
    assert not np.array_equal(other.ask(), make_optimizer(kind, np.zeros(5), 6, 0.3, (-1.0, 1.0), seed=11).ask())


@pytest.mark.parametrize("kind,growth_cma", [("cma", "warm"), ("cma", "reset"), ("ars", "warm"), ("rwg", "warm")])
def test_global_np_random_state_is_never_used(kind, growth_cma):
    np.random.seed(123)
    before = np.random.get_state()
    opt = make_optimizer(kind, np.zeros(5), 4, 0.3, (-1.0, 1.0), seed=2, growth_cma=growth_cma)
    run(opt, 10)  # popsize 4 turns pycma's mirrored sampling on
    g = np.array(GROWTH_MAPS["copy"])
    opt.grow(g, new_weights_for(opt, g))
    run(opt, 10)
    after = np.random.get_state()
    assert before[0] == after[0] and np.array_equal(before[1], after[1]) and before[2:] == after[2:]


def test_quiet_no_files_no_output_no_warnings(tmp_path, monkeypatch, capfd):
    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        opt = make_optimizer("cma", np.zeros(5), 8, 0.3, (-1.0, 1.0), seed=0)
        run(opt, 20)
        g = np.array(GROWTH_MAPS["root"])
        opt.grow(g, new_weights_for(opt, g))
        run(opt, 5)
        opt.es.stop()
    assert [str(w.message) for w in caught] == []
    assert list(tmp_path.iterdir()) == []
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_pycma_stopping_criteria_are_off_and_ask_survives_a_triggered_one():
    opt = make_optimizer("cma", np.zeros(5), 8, 0.3, (-1.0, 1.0), seed=0)
    for _ in range(30):  # flat fitness stops a default pycma run within a few iterations
        X = opt.ask()
        opt.tell(X, np.zeros(len(X)))
    assert dict(opt.es.stop()) == {}
    opt.es.opts["maxiter"] = 1  # force a criterion to trigger
    assert "maxiter" in opt.es.stop(check_in_same_iteration=True)
    X = opt.ask()
    assert X.shape == (8, 5)
    opt.tell(X, quadratic(X))
    assert opt.generation == 31


# ----------------------------------------------------------------------------- checkpoints


@pytest.mark.parametrize("kind,growth_cma", [("cma", "warm"), ("cma", "reset"), ("ars", "warm"), ("rwg", "warm")])
def test_a_pickled_optimizer_continues_identically(kind, growth_cma):
    opt = make_optimizer(kind, np.zeros(5), 6, 0.3, (-1.0, 1.0), seed=4, growth_cma=growth_cma)
    run(opt, 8)
    g = np.array(GROWTH_MAPS["inner"])
    opt.grow(g, new_weights_for(opt, g))
    run(opt, 3)
    clones = [pickle.loads(pickle.dumps(opt))]
    if kind == "cma":
        for c in clones:  # one generator, shared by the wrapper and pycma's sampler
            assert c.rng is c.es.sm.randn.rng is c.es.opts["randn"].rng
    expected = run(opt, 10)
    for c in clones:
        assert (c.generation, c.dim) == (11, 8)
        got = run(c, 10)
        for x, y in zip(expected, got):
            np.testing.assert_array_equal(x, y)
        np.testing.assert_array_equal(c.mean, opt.mean)


def test_checkpoint_restored_in_another_process_continues_identically(tmp_path):
    """Python's string hash differs between processes; pycma's archives must not matter."""
    script = """
import json, pickle, sys
import numpy as np
from treevo.optimizers import make_optimizer
mode, path = sys.argv[1], sys.argv[2]
def f(X):
    return -np.sum((X[:, :3] - 0.5) ** 2, axis=1)
if mode == "first":
    opt = make_optimizer("cma", np.zeros(3), 4, 0.3, (-1.0, 1.0), seed=9)  # popsize 4: mirrors
    for _ in range(12):
        X = opt.ask(); opt.tell(X, f(X))
    opt.grow(np.array([-1, 0, 1, 2, 0, 1, 2]), np.full(7, 0.1))
    for _ in range(3):
        X = opt.ask(); opt.tell(X, f(X))
    open(path, "wb").write(pickle.dumps(opt))
else:
    opt = pickle.loads(open(path, "rb").read())
asked = []
for _ in range(8):
    X = opt.ask(); asked.append(X.tolist()); opt.tell(X, f(X))
print(json.dumps(asked))
"""
    path = tmp_path / "state.pkl"
    outputs = []
    for mode, hashseed in [("first", "1"), ("second", "2")]:
        env = dict(os.environ, PYTHONHASHSEED=hashseed)  # treevo importable as in this process
        proc = subprocess.run(
            [sys.executable, "-c", script, mode, str(path)], env=env, capture_output=True, text=True, check=True
        )
        outputs.append(json.loads(proc.stdout))
    assert outputs[0] == outputs[1]


# ----------------------------------------------------------------------------- warm growth


@pytest.mark.parametrize("name", list(GROWTH_MAPS))
def test_warm_grow_maps_the_distribution(name):
    g = GROWTH_MAPS[name]
    opt = trained_cma()
    old_mean, old_sigma = opt.mean, opt.sigma
    old_C = opt.es.sm.C.copy()
    old_C_sym = (old_C + old_C.T) / 2  # what pycma decomposes; old_C is symmetric up to rounding
    old_pc = opt.es.pc.copy()
    assert np.abs(old_C - np.diag(np.diag(old_C))).max() > 1e-3 * np.diag(old_C).max()  # learned correlations
    w = new_weights_for(opt, g)
    opt.grow(np.array(g), w)

    G = np.array(g)
    src = np.maximum(G, 0)
    kept, copies, fresh = kept_copy_fresh(g)
    C = opt.es.sm.C
    assert opt.dim == len(g) and opt.es.N == len(g) and opt.popsize == 20
    assert opt.sigma == old_sigma
    np.testing.assert_array_equal(opt.mean, np.where(G >= 0, old_mean[src], w))
    # kept coordinates: exactly the old C
    np.testing.assert_array_equal(C[np.ix_(kept, kept)], old_C_sym[np.ix_(src[kept], src[kept])])
    np.testing.assert_allclose(C[np.ix_(kept, kept)], old_C[np.ix_(src[kept], src[kept])], rtol=1e-13, atol=0)
    # copies: variance 2 C[s,s], covariance C[s,s] with the twin, the old covariances otherwise
    for i in copies:
        s = g[i]
        twin = g.index(s)
        assert C[i, i] == 2 * old_C_sym[s, s]
        assert C[i, twin] == C[twin, i] == old_C_sym[s, s]
        others = [j for j in range(len(g)) if g[j] >= 0 and j != i]
        np.testing.assert_array_equal(C[i, others], old_C_sym[s, src[others]])
    # fresh: absolute std sigma0 under the kept sigma, uncorrelated
    for i in fresh:
        assert C[i, i] == (0.3 / old_sigma) ** 2
        assert np.count_nonzero(C[i]) == 1
    # a proper covariance matrix, and the one the sampler really uses
    np.testing.assert_array_equal(C, C.T)
    assert np.linalg.eigvalsh(C).min() > 0
    np.linalg.cholesky(C)
    B, D = opt.es.sm.B, opt.es.sm.D
    np.testing.assert_allclose(B @ np.diag(D**2) @ B.T, C, rtol=0, atol=1e-10 * np.abs(C).max())
    np.testing.assert_array_equal(opt.es.C, C)
    # evolution paths: pc mapped through A, ps zero; a fresh iteration count
    np.testing.assert_array_equal(opt.es.pc, np.where(G >= 0, old_pc[src], 0.0))
    np.testing.assert_array_equal(opt.es.adapt_sigma.ps, np.zeros(len(g)))
    assert opt.es.countiter == 0 and opt.generation == 25 and opt.growths == 1


@pytest.mark.parametrize("name", ["copy", "root"])
def test_samples_after_warm_grow_have_covariance_sigma2_C(name):
    g = GROWTH_MAPS[name]
    opt = trained_cma()
    opt.grow(np.array(g), new_weights_for(opt, g))
    expected = opt.sigma**2 * opt.es.sm.C
    X = np.concatenate([opt.ask() for _ in range(1000)])  # 20000 samples, fixed seed
    scale = np.sqrt(np.outer(np.diag(expected), np.diag(expected)))
    residual = (np.cov(X, rowvar=False) - expected) / scale  # ~N(0, 1/n) per entry
    assert np.abs(residual).max() < 0.05
    assert np.all(np.abs(X.mean(axis=0) - opt.mean) < 0.05 * np.sqrt(np.diag(expected)))
    _, _, fresh = kept_copy_fresh(g)
    if fresh:
        np.testing.assert_allclose(X[:, fresh].std(axis=0), 0.3, rtol=0.05)


def test_warm_grow_folds_pycma_conditioning_alleviation_back():
    """If pycma moved scales (sigma_vec) or correlations (geno-pheno map) out of C, grow uses the real distribution."""
    reference = trained_cma(seed=2)
    for alleviate in ("alleviate_conditioning_in_coordinates", "alleviate_conditioning"):
        opt = trained_cma(seed=2)
        old_C = opt.es.sm.C.copy()
        opt.es.sm.update_now(-1)  # pycma alleviates from the last decomposition; make it current
        getattr(opt.es, alleviate)(1.0)  # as if the condition limit had been reached
        assert not np.allclose(opt.es.sm.C, old_C)
        g = GROWTH_MAPS["root"]
        w = new_weights_for(opt, g)
        opt.grow(np.array(g), w)
        ref = pickle.loads(pickle.dumps(reference))
        ref.grow(np.array(g), w)
        # pycma's alleviation restarts C at diag(exp(1e-4 i / n)), not exactly I: 1e-4 relative
        np.testing.assert_allclose(opt.es.sm.C, ref.es.sm.C, rtol=0, atol=1e-3 * np.abs(ref.es.sm.C).max())
        np.testing.assert_allclose(opt.mean, ref.mean, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(opt.es.pc, ref.es.pc, rtol=1e-9, atol=1e-12)
        assert opt.sigma == ref.sigma


def test_warm_grow_keeps_the_policy_of_a_real_tree():
    """The mapped mean, loaded into the grown tree, acts exactly like the old mean in the old tree."""
    from treevo import Tree

    tree = Tree(3, 2, seed=0)
    opt = make_optimizer("cma", tree.get_weights(), 8, 0.3, (-1.0, 1.0), seed=0)
    target = np.linspace(-1, 1, tree.num_weights)
    for _ in range(10):
        X = opt.ask()
        opt.tell(X, -np.sum((X - target) ** 2, axis=1))
    obs = np.random.default_rng(0).uniform(-2, 2, size=(200, 3))
    for seed in range(3):
        tree.set_weights(opt.mean)
        before = tree.activate_batch(obs)
        growth_map = tree.add_node(seed)
        opt.grow(growth_map, tree.get_weights())
        assert opt.dim == tree.num_weights
        tree.set_weights(opt.mean)
        np.testing.assert_array_equal(tree.activate_batch(obs), before)
        X = opt.ask()
        opt.tell(X, -np.sum(X**2, axis=1))


@settings(max_examples=60, deadline=None)
@given(
    old_dim=st.integers(1, 6),
    data=st.data(),
    seed=st.integers(0, 2**32 - 1),
    sigma=st.floats(0.01, 2.0),
    sigma0=st.floats(0.05, 1.0),
)
def test_warm_start_properties(old_dim, data, seed, sigma, sigma0):
    growth_map = data.draw(st.lists(st.integers(-1, old_dim - 1), min_size=1, max_size=14))
    rng = np.random.default_rng(seed)
    L = rng.standard_normal((old_dim, old_dim))
    C = L @ L.T + 0.1 * np.eye(old_dim)
    mean, pc, w = rng.standard_normal(old_dim), rng.standard_normal(old_dim), rng.standard_normal(len(growth_map))
    new = warm_start(mean, C, pc, sigma, sigma0, np.array(growth_map), w)
    g = np.array(growth_map)
    A = np.zeros((len(g), old_dim))
    A[g >= 0, g[g >= 0]] = 1.0
    kept, copies, fresh = kept_copy_fresh(growth_map)
    d = np.zeros(len(g))
    d[copies] = C[g[copies], g[copies]]
    d[fresh] = (sigma0 / sigma) ** 2
    np.testing.assert_allclose(new.C, A @ C @ A.T + np.diag(d), rtol=1e-15, atol=0)
    np.testing.assert_array_equal(new.C[np.ix_(kept, kept)], C[np.ix_(g[kept], g[kept])])
    np.testing.assert_array_equal(new.C, new.C.T)
    assert np.linalg.eigvalsh(new.C).min() > 0
    np.testing.assert_array_equal(new.mean, np.where(g >= 0, A @ mean, w))
    np.testing.assert_array_equal(new.pc, A @ pc)


# ----------------------------------------------------------------------------- reset growth


def test_reset_grow_starts_a_new_cma_es():
    opt = trained_cma(growth_cma="reset")
    twin = trained_cma(growth_cma="reset")
    g = np.array(GROWTH_MAPS["root"])
    opt.grow(g, new_weights_for(opt, g))
    twin.grow(g, new_weights_for(twin, g))
    assert opt.dim == len(g) and opt.es.N == len(g)
    assert np.all(opt.mean >= -1.0) and np.all(opt.mean < 1.0)
    assert not np.allclose(opt.mean[3:8], trained_cma().mean)  # not the old mean
    assert opt.sigma == 0.3 and opt.es.countiter == 0
    np.testing.assert_allclose(opt.es.sm.C, np.eye(len(g)), atol=1e-3)
    np.testing.assert_array_equal(opt.es.pc, np.zeros(len(g)))
    np.testing.assert_array_equal(opt.mean, twin.mean)  # deterministic from seed and growth count
    assert opt.ask().shape == (20, len(g))


# ----------------------------------------------------------------------------- invalid arguments


def test_invalid_construction_arguments():
    x0 = np.zeros(5)
    cases = [
        (("adam", x0, 8, 0.3, (-1, 1), 0), {}, "kind"),
        (("cma", x0, 8, 0.3, (-1, 1), 0), {"growth_cma": "hot"}, "growth_cma"),
        (("cma", x0, 1, 0.3, (-1, 1), 0), {}, "popsize"),
        (("rwg", x0, 0, 0.3, (-1, 1), 0), {}, "popsize"),
        (("cma", x0, 8, 0.0, (-1, 1), 0), {}, "sigma0"),
        (("cma", x0, 8, 0.3, (1, -1), 0), {}, "x0_range"),
        (("rwg", x0, 8, 0.3, (1,), 0), {}, "x0_range"),
        (("cma", x0, 8, 0.3, (-1, 1), -1), {}, "seed"),
        (("cma", np.array([0.0, np.nan]), 8, 0.3, (-1, 1), 0), {}, "x0"),
        (("rwg", np.zeros((2, 2)), 8, 0.3, (-1, 1), 0), {}, "x0"),
    ]
    for args, kwargs, word in cases:
        with pytest.raises(ValueError, match=word):
            make_optimizer(*args, **kwargs)


@pytest.mark.parametrize("kind", ["cma", "ars", "rwg"])
def test_invalid_tell_and_grow_arguments(kind):
    opt = make_optimizer(kind, np.zeros(5), 6, 0.3, (-1.0, 1.0), seed=0)
    X = opt.ask()
    with pytest.raises(ValueError, match="fitness"):
        opt.tell(X, np.zeros(5))
    with pytest.raises(ValueError, match="fitness"):
        opt.tell(X, np.zeros((6, 1)))
    with pytest.raises(ValueError, match="NaN"):
        opt.tell(X, np.full(6, np.nan))
    with pytest.raises(ValueError, match="solutions"):
        opt.tell(X[:, :4], np.zeros(6))
    assert opt.generation == 0
    g = np.array(GROWTH_MAPS["copy"])
    w = np.zeros(len(g))
    with pytest.raises(ValueError, match="growth_map has length 10 but new_weights has length 9"):
        opt.grow(g, w[:-1])
    with pytest.raises(ValueError, match=r"growth_map entries .*\[5\] at positions \[9\]"):
        opt.grow(np.r_[g[:-1], 5], w)
    with pytest.raises(ValueError, match="growth_map entries"):
        opt.grow(np.r_[g[:-1], -2], w)
    with pytest.raises(ValueError, match="growth_map must be a non-empty 1-D integer array"):
        opt.grow(g.astype(float), w)
    with pytest.raises(ValueError, match="new_weights"):
        opt.grow(g, np.full(len(g), np.inf))
    assert opt.dim == 5  # nothing changed
    opt.tell(X, quadratic(X))
    assert opt.generation == 1




# ----------------------------------------------------------------------------- augmented random search


def test_ars_asks_antithetic_pairs_and_climbs():
    opt = make_optimizer("ars", np.zeros(5), 16, 0.05, (-1.0, 1.0), seed=3, step_size=0.05)
    X = opt.ask()
    np.testing.assert_allclose((X[0::2] + X[1::2]) / 2, np.zeros((8, 5)), atol=1e-15)  # pairs mirror theta
    opt.tell(X, quadratic(X))
    start = quadratic(np.zeros((1, 5)))[0]
    run(opt, 150)
    assert quadratic(opt.mean[None, :])[0] > 0.99 * start  # it moves toward the target (start < 0) ...
    assert np.linalg.norm(opt.mean - TARGET) < 0.1 * np.linalg.norm(TARGET)  # ... and gets close


def test_ars_steps_along_the_best_directions_only():
    opt = make_optimizer("ars", np.zeros(2), 4, 1.0, (-1.0, 1.0), seed=0, step_size=1.0, top_directions=1)
    X = opt.ask()
    deltas = X[0::2]  # theta = 0, noise 1: the directions themselves
    fitness = np.array([5.0, -5.0, 1.0, 0.0])  # direction 0 is the better pair
    opt.tell(X, fitness)
    spread = np.std([5.0, -5.0])
    np.testing.assert_allclose(opt.mean, (5.0 - -5.0) * deltas[0] / spread)


def test_ars_grows_theta_through_the_map_and_rejects_odd_populations():
    opt = make_optimizer("ars", np.array([1.0, 2.0, 3.0]), 4, 0.1, (-1.0, 1.0), seed=0)
    opt.grow(np.array([-1, -1, 0, 1, 2, 0, 1, 2]), np.full(8, 0.5))
    np.testing.assert_array_equal(opt.mean, [0.5, 0.5, 1.0, 2.0, 3.0, 1.0, 2.0, 3.0])
    assert opt.ask().shape == (4, 8)
    with pytest.raises(ValueError, match="popsize must be even"):
        make_optimizer("ars", np.zeros(3), 5, 0.1, (-1.0, 1.0), seed=0)
    with pytest.raises(ValueError, match="top_directions must be from 1 to popsize / 2 = 2"):
        make_optimizer("ars", np.zeros(3), 4, 0.1, (-1.0, 1.0), seed=0, top_directions=3)


def test_a_warm_growth_raises_a_collapsed_sigma_to_its_floor():
    for floor, expected in ((0.0, None), (0.5, 0.15), (1e-12, None)):  # a floor below sigma changes nothing
        opt = make_optimizer("cma", np.zeros(5), 10, 0.3, (-1.0, 1.0), seed=3, sigma_floor=floor)
        run(opt, 150)  # converged on the quadratic: sigma far below 0.3
        collapsed = opt.sigma
        assert collapsed < 0.01
        g = np.array(GROWTH_MAPS["root"])
        opt.grow(g, new_weights_for(opt, g))
        assert opt.sigma == (expected if expected is not None else collapsed)
    with pytest.raises(ValueError, match="sigma_floor"):
        make_optimizer("cma", np.zeros(5), 10, 0.3, (-1.0, 1.0), seed=3, sigma_floor=-1.0)
