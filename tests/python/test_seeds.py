"""The seed streams (seeds.py): no two of them can draw the same numbers, and held-out seeds are never training ones."""

import inspect
import itertools

import numpy as np
import pytest

from treevo import _core, seeds

POOL = 4  # numpy's SeedSequence pool size, in 32-bit words


def _words(value: int) -> list[int]:
    """An integer as SeedSequence reads it: little-endian 32-bit words, at least one."""
    words = [value & 0xFFFFFFFF]
    while value >> 32:
        value >>= 32
        words.append(value & 0xFFFFFFFF)
    return words


def normalised(key: list[int], spawn_key: tuple[int, ...] = ()) -> tuple[int, ...]:
    """What a SeedSequence's state depends on: the key's words, padded with zeros to the pool
    size (so [a, b, 0] is [a, b]); a spawn key's words follow the padded key."""
    words = [w for v in key for w in _words(v)]
    if spawn_key:
        words += [0] * (POOL - len(words)) + [w for v in spawn_key for w in _words(v)]
    return tuple(words + [0] * (POOL - len(words)))


def _state(key: list[int], spawn_key: tuple[int, ...] = ()) -> tuple[int, ...]:
    return tuple(np.random.SeedSequence(key, spawn_key=spawn_key).generate_state(8).tolist())


def test_the_trailing_zero_trap_is_real_and_normalised_keys_are_numpys():
    # The trap itself: [a, b, 0] draws what [a, b] draws (generation b's episodes).
    assert seeds.draw([5, 3, 0], 20) == seeds.draw([5, 3], 20)
    assert seeds.draw([5, 3, 1], 20) != seeds.draw([5, 3], 20)
    # The normalisation agrees with numpy both ways: equal states exactly for equal normalised keys.
    keys = [[5, 3], [5, 3, 0], [5, 3, 0, 0], [5, 3, 0, 0, 0], [5, 3, 1], [5, 0, 3], [1, 2, 3, 4], [1, 2, 3, 4, 0],
            [1, 2**32], [1, 0, 1], [2**32 + 1, 7], [1, 1, 7], [0], [], [0, 0], [5, 2, 0, 0, 7]]
    spawned = [([5], (3,)), ([5, 0, 0, 0], (3,)), ([5, 0, 0, 0, 3], ()), ([5, 3], ())]
    cases = [(k, ()) for k in keys] + spawned
    for (a, sa), (b, sb) in itertools.combinations(cases, 2):
        assert (normalised(a, sa) == normalised(b, sb)) == (_state(a, sa) == _state(b, sb)), (a, sa, b, sb)


# Each stream's indices over a realistic range: runs of up to 20 000 generations, 1 000 growths or
# tool rounds, 100 restarts, refine rounds of up to 40 stages.
INDICES = {
    "generation": [(g,) for g in range(20_000)],
    "start": [(k,) for k in range(100)],
    "confirmation": [(n,) for n in range(1, 20_000)],  # n >= 1: the first follows generation 0's tell
    "growth": [(k,) for k in range(1_000)],
    "failures": [(k,) for k in range(1_000)],
    "shape": [()],
    "init": [(k,) for k in range(100)],
    "simplify": [()],
    "distill": [(r,) for r in range(1_000)],
    "prune": [()],
    "refine_stage": [(r, k) for r in range(1_000) for k in range(40)],
    "refine_ties": [(r,) for r in range(1_000)],
    "refine_labels": [(r,) for r in range(1_000)],
    "net_check": [(k,) for k in range(1, 1_000)],  # checks count from 1
    "net_confirmation": [(k,) for k in range(1, 1_000)],
    "timing": [()],
}
# Keys that must stay shared, each with why; any other shared key fails the test.
KEPT = {
    # The start point of every run, the default LunarLander one of seed 0 included, is drawn from
    # generation 0's key: separating them would change every recorded run.
    frozenset({("start", (0,)), ("generation", (0,))}),
}


def test_every_stream_is_enumerated():
    streams = {name for name, f in vars(seeds).items() if inspect.isfunction(f) and f.__module__ == seeds.__name__
               and not name.startswith("_")}
    assert set(INDICES) == streams - {"draw", "generation_seeds", "held_out"}


def test_no_two_streams_can_draw_the_same_numbers():
    owner: dict[tuple[int, ...], tuple] = {}
    shared = []
    for seed in (0, 1, 12345, 2**31 - 1):  # below 2^32, a seed is a key's first word: seeds never meet
        for name, indices in INDICES.items():
            for index in indices:
                key = normalised(getattr(seeds, name)(seed, *index))
                if key in owner:
                    shared.append((owner[key], (seed, name, index)))
                else:
                    owner[key] = (seed, name, index)
        # The optimisers' SeedSequence(seed, spawn_key=(growths,)) is five words: never one of these.
        assert not any(normalised([seed], (k,)) in owner for k in range(1_000))
    assert all(a[0] == b[0] for a, b in shared)  # a seed's keys meet only its own
    assert {frozenset({a[1:], b[1:]}) for a, b in shared} == KEPT
    assert len(shared) == 4 * len(KEPT)  # once per seed


def test_a_seed_past_32_bits_keeps_its_streams_apart():
    seed = 2**40 + 3  # two words: [3, 256]
    keys = [normalised(getattr(seeds, name)(seed, *index)) for name, indices in INDICES.items()
            for index in indices[:50]]
    assert len(keys) - len(set(keys)) == len(KEPT)


def test_held_out_seeds_follow_the_base_and_never_meet_training_seeds():
    assert seeds.held_out(5, 2) == [2**31 + 5, 2**31 + 6]
    train = {s for g in range(200) for s in seeds.draw(seeds.generation(0, g), 3)}
    assert max(train) < seeds.TRAIN_SEED_LIMIT <= min(seeds.held_out(0, 100)) == _core.HELD_OUT_SEED_BASE
    with pytest.raises(ValueError, match="is too large"):
        seeds.held_out(2**64 - 2**31, 1)


def test_training_streams_keep_the_keys_of_the_default_run():
    # The default LunarLander run of seed 0 draws generations, start points and confirmations:
    # their keys (train.py's today) must not move.
    assert seeds.generation(0, 171) == [0, 171]
    assert seeds.start(0, 0) == [0, 0] and seeds.start(0, 3) == [0, 4, 3]
    assert seeds.confirmation(0, 172) == [0, 2, 172]
