"""`treevo refine`: a paired local search over an axis tree's thresholds and leaf actions.

CMA-ES re-training of a distilled axis tree is noise-bound (``results/lunar_lander_axis/``):
a step changes the action in a few states, and five episodes per individual cannot tell a
gain of 5 from luck. A move here changes one node: a constant leaf chooses another action
(discrete actions), or an axis split's threshold moves by 0.1 or 0.3 of its feature's
standard deviation over the policy's own episodes, either way. Every move is played on the
same seeds as the current tree (common random numbers): most episodes never reach the
node, so the paired difference is mostly zero and its noise is small. Each round

1. screens the moves by successive halving: all of them on ``screen`` fresh seeds, the better
   half on twice as many fresh ones, and so on down to ``candidates``,
2. plays those on ``verify`` fresh seeds and keeps the ones that gain
   more than 1.5 standard errors there (the best per node),
3. plays their combination against the current tree on another ``verify`` fresh seeds and
   takes it if it gains there, else the best single move (which passed step 2).

The shape, the features and the weight count never change. Every seed is drawn below 2^31
(the training range, never a held-out seed).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .envs import training_seeds
from .evaluation import Evaluator, make_evaluator
from .policy import Policy
from .runner import EpisodeSettings
from .search_space import observation_moments

# default_rng([seed, 7, round + 1, stage + 1]) for each stage of a round:
# apart from training's ([seed, g], [seed, 2, n]), simplify's (3) and distill's (6) streams.
_SEED_STREAM = 7
THRESHOLD_STEPS = (-0.3, -0.1, 0.1, 0.3)  # in units of the tested feature's std
_SIGNIFICANCE = 1.5  # standard errors a verified gain must exceed


def refine_seeds(seed: int, round_: int, stage: int, episodes: int) -> list[int]:
    """The seeds of a round's stage (the screen's halvings, then verify, then check): below 2^31."""
    return training_seeds([seed, _SEED_STREAM, round_ + 1, stage + 1], episodes)


@dataclass
class Move:
    node: int  # the first flat weight of the node it changes
    weights: np.ndarray  # the whole tree's weights after the move
    text: str


@dataclass
class Round:
    moves: list[str]  # taken this round (empty: none passed)
    gain: float  # mean paired gain on the round's check seeds (0 when nothing was taken)
    score: float  # the tree's mean return on the check seeds after the round (nan when none were played)
    check: list[int]  # the seeds its moves were checked on (empty when none passed)


@dataclass
class Refined:
    policy: Policy
    start: float  # the given policy's mean return on round 0's first screen seeds
    rounds: list[Round] = field(default_factory=list)
    env_steps: int = 0

    def text(self) -> str:
        taken = sum(len(r.moves) for r in self.rounds)
        return (f"{taken} moves in {sum(bool(r.moves) for r in self.rounds)} of {len(self.rounds)} rounds, "
                f"gaining {sum(r.gain for r in self.rounds):+.2f} on their check seeds; {self.env_steps:,} env steps")


def moves(policy: Policy, weights: np.ndarray, stds: np.ndarray) -> list[Move]:
    """Every single-node move from `weights`: each constant leaf to each other action (discrete
    action spaces), each axis threshold by each of THRESHOLD_STEPS x its feature's std."""
    tree, space = policy.tree, policy.action_space
    found: list[Move] = []
    features = tree.axis_features()
    for k, i in enumerate(np.flatnonzero(features >= 0)):  # one threshold per axis split, in pre-order
        f = int(features[i])
        for step in THRESHOLD_STEPS:
            w = weights.copy()
            w[i] += step * stds[f]
            found.append(Move(int(i), w, f"axis split {k + 1} (x{f}): threshold {weights[i]:.4g} -> {w[i]:.4g}"))
    if space.type == "discrete":
        n = tree.outputs
        constant = np.flatnonzero(tree.weight_roles() == 2)
        for k, first in enumerate(constant[::n]):  # a constant leaf's outputs are consecutive, `outputs` of them
            current = int(space.decode(weights[first:first + n])) - space.start
            for action in range(n):
                if action != current:
                    w = weights.copy()
                    w[first:first + n] = np.eye(n)[action]
                    found.append(Move(int(first), w, f"constant leaf {k + 1}: action {current} -> {action}"))
    return found


def _paired_gains(evaluator: Evaluator, current: np.ndarray, rows: list[np.ndarray], seeds: list[int]
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Mean and standard error of each row's return minus the current tree's, seed by seed;
    the current tree's returns; the env steps played."""
    played = evaluator.evaluate(np.vstack([current, *rows]), seeds)
    diffs = played.raw_returns[1:] - played.raw_returns[0]
    se = diffs.std(axis=1, ddof=1) / np.sqrt(len(seeds))  # every stage plays at least 2 seeds
    return diffs.mean(axis=1), se, played.raw_returns[0], played.steps


def _screen(evaluator: Evaluator, current: np.ndarray, options: list[Move], episodes: int, keep: int,
            seeds: Callable[[int, int], list[int]], note: Callable[[str], None] = lambda _: None
            ) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Successive halving: every move on `episodes` fresh seeds, then the better half on twice as
    many fresh ones, and so on until at most `keep` are left; a move's rank is its mean paired gain
    over all the seeds it played. The `keep` best (best first), the current tree's returns on the
    first stage, the env steps played and the last stage's number."""
    alive, total, stage, steps, first = np.arange(len(options)), np.zeros(len(options)), 0, 0, None
    while True:
        note(f"screening {alive.size} moves on {episodes} fresh episodes")
        gains, _, base, played = _paired_gains(evaluator, current, [options[j].weights for j in alive],
                                               seeds(stage, episodes))
        total[alive] += gains * episodes
        steps += played
        first = base if first is None else first
        alive = alive[np.argsort(-total[alive], kind="stable")]
        if alive.size <= keep:
            return alive, first, steps, stage
        alive = alive[:max(keep, (alive.size + 1) // 2)]
        stage, episodes = stage + 1, 2 * episodes


def refine(policy: Policy, env_id: str | None, *, rounds: int = 20, screen: int = 10, verify: int = 100,
           candidates: int = 16, seed: int = 0, workers: int = 0, note: Callable[[str], None] = lambda _: None,
           on_round: Callable[[Policy], None] = lambda _: None) -> Refined:
    """`on_round` gets the tree after every round that changed it (to save it as it goes)."""
    env_id = env_id or policy.env_id
    if not env_id:
        raise ValueError("the policy names no environment; pass --env")
    for name, value, least in (("--rounds", rounds, 1), ("--screen", screen, 2), ("--verify", verify, 2),
                               ("--candidates", candidates, 1)):
        if value < least:
            raise ValueError(f"{name}: expected at least {least}, got {value}")
    tree = policy.tree
    if not (tree.axis_features() >= 0).any() and not (
            policy.action_space.type == "discrete" and (tree.weight_roles() == 2).any()):
        raise ValueError("refine moves axis thresholds and discrete constant leaves; the tree has neither "
                         "(train with tree.split = \"axis\" and tree.leaf = \"constant\", or treevo distill)")
    current = tree.get_weights()
    # Observation sums ride along (observe=True) for the features' spread.
    evaluator = make_evaluator("process", EpisodeSettings(env_id, 10**9, observe=True), workers)
    result = Refined(Policy.from_dict(policy.to_dict()), 0.0)
    try:
        evaluator.set_tree(tree)
        start = evaluator.evaluate(current[None, :], refine_seeds(seed, 0, 0, screen))
        _, stds = observation_moments(start.observation_sums())
        result.start, result.env_steps = float(start.raw_returns.mean()), start.steps
        for r in range(rounds):
            options = moves(policy, current, stds)
            top, base, steps, stage = _screen(evaluator, current, options, screen, candidates,
                                              lambda stage, n: refine_seeds(seed, r, stage, n),
                                              lambda line: note(f"round {r + 1}/{rounds}: {line}"))
            result.env_steps += steps
            verified, se, _, steps = _paired_gains(evaluator, current, [options[j].weights for j in top],
                                                   refine_seeds(seed, r, stage + 1, verify))
            result.env_steps += steps
            passed: list[Move] = []
            for k in np.argsort(-verified, kind="stable"):
                move = options[top[k]]
                if verified[k] > _SIGNIFICANCE * se[k] and all(p.node != move.node for p in passed):
                    passed.append(move)
            if not passed:
                result.rounds.append(Round([], 0.0, float("nan"), []))
                note(f"round {r + 1}/{rounds}: {base.mean():.2f} on its screen; no move passed "
                     f"(best verified {verified.max():+.2f})")
                continue
            combined = current.copy()
            for move in passed:
                changed = move.weights != current
                combined[changed] = move.weights[changed]
            tries = [combined] if len(passed) == 1 else [combined, passed[0].weights]
            check = refine_seeds(seed, r, stage + 2, verify)
            gain, _, check_base, steps = _paired_gains(evaluator, current, tries, check)
            result.env_steps += steps
            if gain[0] > 0:
                taken, g, w = [m.text for m in passed], float(gain[0]), combined
            elif len(passed) > 1 and gain[1] > 0:  # the combination lost: its moves interfere
                taken, g, w = [passed[0].text], float(gain[1]), passed[0].weights
            else:
                taken, g, w = [], 0.0, None
            result.rounds.append(Round(taken, g, float(check_base.mean() + g) if taken else float("nan"), check))
            note(f"round {r + 1}/{rounds}: {len(taken)} of {len(passed)} verified moves taken, {g:+.2f} on the "
                 f"check seeds" + (f": {'; '.join(taken)}" if taken else ""))
            if w is not None:
                current = w.copy()
                result.policy.tree.set_weights(current)
                result.policy.tree.reset_activation_counts()
                on_round(result.policy)
    finally:
        evaluator.close()
    result.policy.tree.set_weights(current)
    result.policy.tree.reset_activation_counts()
    return result
