"""Black-box optimisers for the tree's flat weight vector, and how they follow the tree when it grows.

Three optimisers share one small interface (:class:`Optimizer`):

- :class:`CMAOptimizer` wraps ``cma.CMAEvolutionStrategy`` (pycma's ask/tell).
- :class:`AugmentedRandomSearch` is ARS (Mania et al. 2018): antithetic random directions.
- :class:`RandomWeightGuessing` is the thesis' Algorithm 1: uniform guesses, keep the best.

Callers **maximise** fitness. pycma minimises, so :class:`CMAOptimizer` negates
inside ``tell`` and nowhere else.

Randomness comes only from a ``numpy.random.Generator`` seeded with ``seed``
(for CMA-ES it is handed to pycma through its ``'randn'`` option); the global
``np.random`` state is neither read nor changed. After the ``k``-th growth a new
generator seeded from ``(seed, k)`` takes over, so a run is a function of the seed
and of the fitness values alone.

When the tree grows (``tree.add_node`` returns a growth map), ``grow`` carries the
optimiser into the larger space. For CMA-ES with ``growth_cma="warm"`` the search
distribution is mapped (see :func:`warm_start`); ``"reset"`` is the thesis'
behaviour, a new CMA-ES from a random point.

Checkpoints: ``pickle.dumps(opt)`` / ``pickle.loads`` continue a run exactly
(identical ``ask()`` results). Take them between ``tell()`` and the next ``ask()``: pycma
remembers asked-but-not-told solutions under Python's per-process string hash,
so restoring in a *new* process between ``ask`` and ``tell`` would lose that
record.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Protocol, runtime_checkable

import cma
import numpy as np
from cma.sigma_adaptation import CMAAdaptSigmaCSA

__all__ = [
    "AugmentedRandomSearch",
    "CMAOptimizer",
    "Optimizer",
    "RandomWeightGuessing",
    "WarmStart",
    "make_optimizer",
    "warm_start",
]


@runtime_checkable
class Optimizer(Protocol):
    """What the training loop relies on. Fitness is maximised."""

    generation: int

    @property
    def dim(self) -> int: ...
    @property
    def popsize(self) -> int: ...
    @property
    def mean(self) -> np.ndarray: ...
    @property
    def sigma(self) -> float: ...
    def ask(self) -> np.ndarray: ...
    def tell(self, solutions: np.ndarray, fitness: np.ndarray) -> None: ...
    def grow(self, growth_map: np.ndarray, new_weights: np.ndarray) -> None: ...


def make_optimizer(
    kind: str,
    x0: np.ndarray,
    popsize: int,
    sigma0: float,
    x0_range: tuple[float, float],
    seed: int,
    growth_cma: str = "warm",
    step_size: float = 0.02,
    top_directions: int = 0,
    sigma_floor: float = 0.0,
) -> Optimizer:
    """The optimiser ``kind`` ("cma", "ars" or "rwg") for the start weights ``x0``."""
    if kind == "cma":
        return CMAOptimizer(x0, popsize, sigma0, x0_range, seed, growth_cma, sigma_floor)
    if kind == "ars":
        return AugmentedRandomSearch(x0, popsize, sigma0, step_size, top_directions, seed)
    if kind == "rwg":
        return RandomWeightGuessing(x0, popsize, x0_range, seed)
    raise ValueError(f'unknown optimizer kind {kind!r}: expected "cma", "ars" or "rwg"')


# ----------------------------------------------------------------------------- checks


def _vector(x: Any, name: str) -> np.ndarray:
    v = np.array(x, dtype=np.float64)  # a copy
    if v.ndim != 1 or v.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array, got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got non-finite values at {np.flatnonzero(~np.isfinite(v)).tolist()}")
    return v


def _check_popsize(popsize: Any, minimum: int) -> int:
    if isinstance(popsize, bool) or not isinstance(popsize, (int, np.integer)) or popsize < minimum:
        raise ValueError(f"popsize must be an integer >= {minimum}, got {popsize!r}")
    return int(popsize)


def _check_seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def _check_range(x0_range: Any) -> tuple[float, float]:
    try:
        low, high = (float(v) for v in x0_range)
    except (TypeError, ValueError):
        raise ValueError(f"x0_range must be a pair (low, high), got {x0_range!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise ValueError(f"x0_range must be finite with low < high, got {x0_range!r}")
    return low, high


def _check_tell(solutions: Any, fitness: Any, dim: int) -> tuple[np.ndarray, np.ndarray]:
    X = np.array(solutions, dtype=np.float64)
    f = np.array(fitness, dtype=np.float64)
    if X.ndim != 2 or X.shape[1] != dim or X.shape[0] == 0:
        raise ValueError(f"solutions must have shape (n, {dim}) with n >= 1, got {X.shape}")
    if f.shape != (X.shape[0],):
        raise ValueError(f"fitness must be a 1-D array with one value per solution ({X.shape[0]}), got shape {f.shape}")
    if np.any(np.isnan(f)):
        raise ValueError(f"fitness contains NaN at {np.flatnonzero(np.isnan(f)).tolist()}")
    return X, f


def _check_growth(growth_map: Any, new_weights: Any, old_dim: int) -> tuple[np.ndarray, np.ndarray]:
    g = np.asarray(growth_map)
    if g.ndim != 1 or g.size == 0 or not np.issubdtype(g.dtype, np.integer):
        raise ValueError(f"growth_map must be a non-empty 1-D integer array, got dtype {g.dtype} and shape {g.shape}")
    g = g.astype(np.int64)
    w = _vector(new_weights, "new_weights")
    if w.size != g.size:
        raise ValueError(f"growth_map has length {g.size} but new_weights has length {w.size}; they must be equal")
    bad = np.flatnonzero((g < -1) | (g >= old_dim))
    if bad.size:
        raise ValueError(
            f"growth_map entries must be -1 (fresh) or an old index in [0, {old_dim}); "
            f"got {g[bad[:5]].tolist()} at positions {bad[:5].tolist()}"
        )
    return g, w


def _generator(seed: int, growths: int) -> np.random.Generator:
    """The generator for the run segment after ``growths`` growths: one stream per (seed, growths)."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(growths,))))


# ----------------------------------------------------------------------------- warm start


class WarmStart(NamedTuple):
    """The search distribution mapped into the grown space (covariance in units of sigma^2)."""

    mean: np.ndarray
    C: np.ndarray
    pc: np.ndarray


def warm_start(
    mean: np.ndarray,
    C: np.ndarray,
    pc: np.ndarray,
    sigma: float,
    sigma0: float,
    growth_map: np.ndarray,
    new_weights: np.ndarray,
) -> WarmStart:
    """Map the distribution N(mean, sigma^2 C) and the path ``pc`` through ``growth_map``.

    With A the (new x old) selection matrix (row i one-hot at growth_map[i], zero
    where -1), the first occurrence of an old index is its *kept* coordinate, any
    later one a *copy*, and -1 a *fresh* coordinate:

    - mean' = A mean, fresh entries taken from ``new_weights``;
    - C' = A C A^T + D with D diagonal: C[s, s] for a copy of s (variance 2 C[s, s],
      covariance C[s, s] with its twin, so twins stay correlated but can diverge),
      (sigma0 / sigma)^2 for a fresh coordinate (absolute std sigma0 under the
      kept sigma), 0 for kept ones; the kept block of C' is C exactly;
    - pc' = A pc (fresh entries 0).

    Pure function; A is never built, rows and columns are selected by index.
    """
    g = np.asarray(growth_map, dtype=np.int64)
    old = g >= 0
    values, first = np.unique(g, return_index=True)
    kept = np.zeros(g.size, dtype=bool)
    kept[first[values >= 0]] = True
    copy = old & ~kept
    src = g[old]

    C_new = np.zeros((g.size, g.size))
    C_new[np.ix_(old, old)] = C[np.ix_(src, src)]
    extra = np.zeros(g.size)
    extra[copy] = C[g[copy], g[copy]]
    extra[~old] = (sigma0 / sigma) ** 2
    C_new[np.diag_indices(g.size)] += extra

    mean_new = np.array(new_weights, dtype=np.float64)
    mean_new[old] = mean[src]
    pc_new = np.zeros(g.size)
    pc_new[old] = pc[src]
    return WarmStart(mean_new, C_new, pc_new)


# ----------------------------------------------------------------------------- CMA-ES


class _Randn:
    """pycma's ``'randn'`` option: ``randn(lam, N)`` standard normals from one Generator (picklable)."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


def _cma_options(popsize: int, rng: np.random.Generator) -> dict[str, Any]:
    """pycma options: explicit randomness, silent, no files, and no stopping of its own."""
    return {
        "popsize": popsize,
        "randn": _Randn(rng),
        "seed": np.nan,  # "do nothing": pycma must not seed (or read) the global np.random
        "verbose": -9,
        "verb_disp": 0,
        "verb_log": 0,
        "verb_plot": 0,
        "verb_time": False,
        "signals_filename": "",  # never look for a 'cma_signals.in' file
        # CSA always (pycma switches to TPA from 300 weights on): the warm start is defined
        # for CSA's path, and TPA's consistency check draws from the global np.random.
        "AdaptSigma": CMAAdaptSigmaCSA,
        # The training loop decides when to stop. These switch off every criterion of
        # es.stop() that an option can switch off; 'noeffectcoord'/'noeffectaxis' (numerical
        # precision) cannot be. The wrapper never consults es.stop(), and pycma's ask()/tell()
        # do not either, so even a triggered criterion cannot end or break a run.
        "maxiter": np.inf,
        "maxfevals": np.inf,
        "timeout": np.inf,
        "ftarget": -np.inf,
        "tolfun": 0,
        "tolfunhist": 0,
        "tolfunrel": 0,
        "tolx": 0,
        "tolstagnation": 0,
        "tolxstagnation": False,
        "tolflatfitness": np.inf,
        "tolfacupx": np.inf,
        "tolupsigma": np.inf,
        "tolconditioncov": 0,
    }


def _phenotype_distribution(es: cma.CMAEvolutionStrategy) -> WarmStart:
    """(mean, C, pc) of ``es`` in the coordinates of the solutions it returns.

    pycma samples x = T(m + sigma * s * y), y ~ N(0, C) with C = es.sm.C, s =
    es.sigma_vec.scaling and T the geno-pheno map. s and T are identity (and C
    is then returned exactly, up to the symmetrisation pycma applies before every
    eigendecomposition) unless pycma's conditioning alleviation (option
    'conditioncov_alleviate') has moved scales or correlations out of C; fold them
    back so that N(mean, sigma^2 C) is the distribution actually sampled.
    """
    C = (es.sm.C + es.sm.C.T) / 2  # C is only symmetric up to rounding between decompositions
    s = np.broadcast_to(np.asarray(es.sigma_vec.scaling, dtype=np.float64), (es.N,))
    C = C * np.outer(s, s)
    pc = es.pc * s
    mean = np.array(es.gp.pheno(es.mean), dtype=np.float64)
    if not es.gp.isidentity:  # set by es.alleviate_conditioning: pheno = T @ geno
        T = es.gp._tf_matrix
        C = T @ C @ T.T
        C = (C + C.T) / 2
        pc = T @ pc
    return WarmStart(mean, C, pc)


class CMAOptimizer:
    """CMA-ES on the flat weights, maximising fitness, that follows the tree when it grows."""

    kind = "cma"

    def __init__(
        self,
        x0: np.ndarray,
        popsize: int,
        sigma0: float,
        x0_range: tuple[float, float],
        seed: int,
        growth_cma: str = "warm",
        sigma_floor: float = 0.0,
    ) -> None:
        x0 = _vector(x0, "x0")
        self._popsize = _check_popsize(popsize, 2)
        if not (math.isfinite(sigma_floor) and sigma_floor >= 0):
            raise ValueError(f"sigma_floor must be finite and >= 0, got {sigma_floor!r}")
        self.sigma_floor = float(sigma_floor)
        try:
            sigma0 = float(sigma0)
        except (TypeError, ValueError):
            raise ValueError(f"sigma0 must be a number, got {sigma0!r}") from None
        if not (math.isfinite(sigma0) and sigma0 > 0):
            raise ValueError(f"sigma0 must be finite and > 0, got {sigma0!r}")
        self.sigma0 = sigma0
        self.x0_range = _check_range(x0_range)
        self.seed = _check_seed(seed)
        if growth_cma not in ("warm", "reset"):
            raise ValueError(f'growth_cma must be "warm" or "reset", got {growth_cma!r}')
        self.growth_cma = growth_cma
        self.generation = 0
        self.growths = 0
        self.es = self._new_es(x0, _generator(self.seed, 0))

    def _new_es(self, x0: np.ndarray, rng: np.random.Generator) -> cma.CMAEvolutionStrategy:
        return cma.CMAEvolutionStrategy(x0, self.sigma0, _cma_options(self._popsize, rng))

    @property
    def rng(self) -> np.random.Generator:
        """The generator of the current run segment (shared with pycma's sampler)."""
        return self.es.opts["randn"].rng

    @property
    def dim(self) -> int:
        return int(self.es.N)

    @property
    def popsize(self) -> int:
        return self._popsize

    @property
    def mean(self) -> np.ndarray:
        return np.array(self.es.gp.pheno(self.es.mean), dtype=np.float64)

    @property
    def sigma(self) -> float:
        return float(self.es.sigma)

    def ask(self) -> np.ndarray:
        return np.array(self.es.ask(), dtype=np.float64)

    def tell(self, solutions: np.ndarray, fitness: np.ndarray) -> None:
        X, f = _check_tell(solutions, fitness, self.dim)
        self.es.tell(list(X), (-f).tolist())  # pycma minimises
        self.generation += 1

    def grow(self, growth_map: np.ndarray, new_weights: np.ndarray) -> None:
        g, w = _check_growth(growth_map, new_weights, self.dim)
        self.growths += 1
        rng = _generator(self.seed, self.growths)
        if self.growth_cma == "reset":  # the thesis: a new CMA-ES, nothing carried over
            low, high = self.x0_range
            self.es = self._new_es(rng.uniform(low, high, size=g.size), rng)
            return
        # A tree grows because its search stagnated: the grown search needs room to move
        # (on the swing-up, 5-20 x sigma0 made every seed reach its target, docs/experiments.md).
        # At least sigma_floor * sigma0; C keeps its shape, and fresh coordinates still get
        # an absolute std of sigma0.
        sigma = max(self.sigma, self.sigma_floor * self.sigma0)
        mapped = warm_start(*_phenotype_distribution(self.es), sigma, self.sigma0, g, w)
        es = self._new_es(mapped.mean, rng)
        # Step size: kept (or raised to the floor). es.sigma0 stays the user's sigma0, as
        # in the first segment, for pycma's checks relative to the initial step size.
        es.sigma = es._sigma_old = sigma
        # Covariance: install C' into the sampler and decompose it now. A fresh sampler
        # has count_tell == last_update == 0, so its lazy update (in sample()) would keep
        # sampling from the initial identity B, D; update_now(-1) forces _decompose_C,
        # which sets B and D (and symmetrises C, a no-op here). Then refresh es.C/B/D/dC.
        es.sm.C = mapped.C
        es.sm.update_now(-1)
        es._updateBDfromSM(es.sm)
        # Evolution paths. pc lives in the coordinates of C (a mean shift over sigma,
        # ~N(0, C) under random selection), and moving the old weights by d is the same
        # policy change as moving the new ones by A d (kept and copy together, fresh split
        # untouched); so A pc is the image of the old search direction, consistent with
        # C' and kept for the rank-one update. ps (CSA) lives in whitened coordinates
        # C^-1/2 d and is compared with E||N(0, I_n)||; it has no exact image under A
        # (C' is not A C A^T and n changes), and a wrongly scaled ps would change sigma
        # spuriously right after growth. hsig's bias correction also restarts with the
        # new es's iteration count. So ps stays zero, as a fresh es has it.
        es.pc = mapped.pc
        self.es = es



# ----------------------------------------------------------------------------- augmented random search


class AugmentedRandomSearch:
    """Augmented Random Search (Mania, Guy and Recht 2018, V1-t; with the training
    loop's observation normalisation, V2-t) on the flat weights, maximising fitness.

    Each generation asks ``popsize / 2`` antithetic pairs ``theta ± noise * delta``
    (``delta ~ N(0, I)``, pairs adjacent) and steps ``theta`` along the
    ``top_directions`` best directions (by the better of each pair's two fitness
    values), scaled by ``step_size`` over the standard deviation of the fitness
    values used. On growth ``theta`` is carried through the growth map (the same
    policy in the larger space), fresh entries taken from the grown tree.
    """

    kind = "ars"

    def __init__(self, x0: np.ndarray, popsize: int, noise: float, step_size: float, top_directions: int,
                 seed: int) -> None:
        self.theta = _vector(x0, "x0")
        self._popsize = _check_popsize(popsize, 2)
        if self._popsize % 2:
            raise ValueError(f"ARS evaluates antithetic pairs: popsize must be even, got {popsize}")
        directions = self._popsize // 2
        self.top = top_directions or directions
        if not 1 <= self.top <= directions:
            raise ValueError(f"top_directions must be from 1 to popsize / 2 = {directions}, got {top_directions}")
        for name, value in (("noise (sigma0)", noise), ("step_size", step_size)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        self.noise, self.step_size = float(noise), float(step_size)
        self.seed = _check_seed(seed)
        self.rng = _generator(self.seed, 0)
        self.generation = 0
        self._deltas: np.ndarray | None = None

    @property
    def dim(self) -> int:
        return int(self.theta.size)

    @property
    def popsize(self) -> int:
        return self._popsize

    @property
    def mean(self) -> np.ndarray:
        return self.theta.copy()

    @property
    def sigma(self) -> float:
        return self.noise

    def ask(self) -> np.ndarray:
        self._deltas = self.rng.standard_normal((self._popsize // 2, self.dim))
        pairs = np.empty((self._popsize, self.dim))
        pairs[0::2] = self.theta + self.noise * self._deltas
        pairs[1::2] = self.theta - self.noise * self._deltas
        return pairs

    def tell(self, solutions: np.ndarray, fitness: np.ndarray) -> None:
        _, f = _check_tell(solutions, fitness, self.dim)
        if self._deltas is None or f.size != self._popsize:
            raise ValueError(f"tell takes the {self._popsize} solutions of the last ask")
        plus, minus = f[0::2], f[1::2]
        top = np.argsort(-np.maximum(plus, minus), kind="stable")[: self.top]
        spread = np.concatenate([plus[top], minus[top]]).std()
        if spread > 0:  # all equal: no direction is better than another
            step = (plus[top] - minus[top]) @ self._deltas[top]
            self.theta = self.theta + self.step_size / (self.top * spread) * step
        self._deltas = None
        self.generation += 1

    def grow(self, growth_map: np.ndarray, new_weights: np.ndarray) -> None:
        g, w = _check_growth(growth_map, new_weights, self.dim)
        w[g >= 0] = self.theta[g[g >= 0]]  # theta's own policy, grown; fresh entries from new_weights
        self.theta = w
        self._deltas = None


# ----------------------------------------------------------------------------- random weight guessing


class RandomWeightGuessing:
    """The thesis' Algorithm 1: every generation, ``popsize`` uniform guesses in ``x0_range``; keep the best."""

    kind = "rwg"

    def __init__(self, x0: np.ndarray, popsize: int, x0_range: tuple[float, float], seed: int) -> None:
        self.x0 = _vector(x0, "x0")
        self._popsize = _check_popsize(popsize, 1)
        self.x0_range = _check_range(x0_range)
        self.seed = _check_seed(seed)
        self.rng = _generator(self.seed, 0)
        self.generation = 0
        self.best_x: np.ndarray | None = None
        self.best_fitness = -math.inf

    @property
    def dim(self) -> int:
        return int(self.x0.size)

    @property
    def popsize(self) -> int:
        return self._popsize

    @property
    def mean(self) -> np.ndarray:
        """The best guess so far, or x0 (after growth: the grown tree's weights)."""
        return (self.x0 if self.best_x is None else self.best_x).copy()

    @property
    def sigma(self) -> float:
        """Half the width of the guessing range (a fixed description, nothing adapts)."""
        low, high = self.x0_range
        return (high - low) / 2

    def ask(self) -> np.ndarray:
        low, high = self.x0_range
        return self.rng.uniform(low, high, size=(self.popsize, self.dim))

    def tell(self, solutions: np.ndarray, fitness: np.ndarray) -> None:
        X, f = _check_tell(solutions, fitness, self.dim)
        i = int(np.argmax(f))
        if f[i] > self.best_fitness:
            self.best_fitness = float(f[i])
            self.best_x = X[i].copy()
        self.generation += 1

    def grow(self, growth_map: np.ndarray, new_weights: np.ndarray) -> None:
        _, w = _check_growth(growth_map, new_weights, self.dim)
        self.x0 = w
        self.best_x = None
        self.best_fitness = -math.inf

