"""A search's start (the initial tree, a fresh search space, an optimiser at x0) for a run and for
each restart (IPOP: fresh weights, a larger population), and the candidates a run keeps; every random
choice draws from a stream of seeds.py, derived from `config.seed`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._core import Tree
from .config import Config, ConfigError
from . import seeds as streams
from .envs import same_agent
from .evaluation import Evaluator
from .optimizers import Optimizer, make_optimizer
from .policy import Policy
from .search_space import SearchSpace


@dataclass
class Candidate:
    """A policy, its score and the episodes it scored on. `policy` is the current tree's weights
    for the search's best, a policy file's dict for the run's best and a search that ended."""

    score: float = -math.inf
    policy: np.ndarray | dict[str, Any] | None = None
    seeds: list[int] = field(default_factory=list)


def _leaf_functions(node: dict[str, Any]) -> set[str]:
    """The function kinds of a tree description's leaves."""
    return {node["function"]} if "left" not in node else _leaf_functions(node["left"]) | _leaf_functions(node["right"])


def check_fits(tree: Tree, inputs: int, outputs: int, config: Config, problem: str) -> None:
    if (tree.inputs, tree.outputs) != (inputs, outputs):
        raise ConfigError(problem + f"has a tree of {tree.inputs} inputs and {tree.outputs} outputs, "
                                    f"env.id = {config.env.id!r} needs {inputs} and {outputs}", key="env.id")


def initial_tree(config: Config, inputs: int, outputs: int) -> Tree:
    """The tree of `tree.init` (checked against the config and the env), or a new one of `tree.nodes`."""
    if not config.tree.init:
        tree = Tree(inputs, outputs, leaf=config.tree.leaf, split=config.tree.split, seed=config.seed)
        shape = np.random.default_rng(streams.shape(config.seed))
        while tree.num_nodes < config.tree.nodes:  # random leaves; the weights are drawn afterwards
            tree.add_node(int(shape.integers(2**63)), strategy="random")
        return tree
    policy = Policy.load(config.tree.init)  # ValueError names the file and the field
    problem = f"tree.init: {config.tree.init} "
    if policy.env_id is not None and not same_agent(policy.env_id, config.env.id):
        raise ConfigError(problem + f"is a policy for {policy.env_id}, the config trains on {config.env.id}")
    tree = policy.tree
    check_fits(tree, inputs, outputs, config, problem)
    tree.split = config.tree.split  # what growth adds from here; the file's own splits stay as they are
    leaves = _leaf_functions(tree.to_dict())
    if leaves != {config.tree.leaf}:
        raise ConfigError(problem + f"has {'/'.join(sorted(leaves))} leaves, the config says tree.leaf = "
                                    f"{config.tree.leaf!r}")
    if tree.num_nodes > config.growth.max_nodes:
        raise ConfigError(problem + f"has {tree.num_nodes} nodes, more than growth.max_nodes = "
                                    f"{config.growth.max_nodes}")
    return tree


def may_restart(restarts: int, config: Config) -> bool:
    """Whether a search that stagnated and cannot grow may start afresh: `optimizer.restarts` times."""
    return restarts < config.optimizer.restarts


def popsize(config: Config, restart: int) -> int:
    """IPOP: the population of the `restart`-th restart, popsize times restart_popsize ** restart."""
    opt = config.optimizer
    size = math.ceil(opt.popsize * opt.restart_popsize**restart)
    if opt.kind == "ars" and restart:
        size += size % 2  # antithetic pairs; an odd popsize of the config's own stays an error
    return size


def keeps(kept: Candidate | None, ended: Candidate) -> bool:
    """Whether a search that ended short of the target is the one to keep: it beat those before."""
    return kept is None or ended.score > kept.score


def new_search(config: Config, evaluator: Evaluator, shape: tuple[int, int, Any],
               restart: int) -> tuple[Tree, SearchSpace, Optimizer, int]:
    """The initial tree, a fresh search space (its normaliser new) and an optimiser at x0, for the run's
    start (restart 0) or its `restart`-th restart: fresh weights and seed, `popsize`; with tree.init, every
    start is at its policy, under a normaliser that has observed the policy's own episodes (their steps)."""
    inputs, outputs, action_space = shape
    tree, opt, played = initial_tree(config, inputs, outputs), config.optimizer, None
    if config.tree.init and opt.normalize_observations:  # else the first generation's moments rescale every weight
        evaluator.set_tree(tree)
        seeds = streams.draw(streams.init(config.seed, restart), opt.popsize * config.env.episodes)
        played = evaluator.evaluate(tree.get_weights()[None, :], seeds)
    centre = (config.tree.box_leaves == "centred" and not hasattr(action_space, "n")
              and config.tree.leaf in ("linear", "constant"))
    space = SearchSpace(inputs, centre_leaves=centre, normalize=opt.normalize_observations)
    rng = np.random.default_rng(streams.start(config.seed, restart))
    if config.tree.init:  # the search starts at the policy's weights
        if played is not None:
            space.observe(played)
        x0 = space.from_tree(tree, tree.get_weights())
        if config.tree.keep_zeros:
            space.zero_terms = (tree.weight_roles() <= 1) & (tree.get_weights() == 0.0)  # not constants
    else:
        x0 = rng.uniform(*opt.x0_range, tree.num_weights)
        tree.set_weights(space.to_tree(tree, x0))
    seed = config.seed if restart == 0 else int(rng.integers(2**63))
    optimizer = make_optimizer(opt.kind, x0, popsize=popsize(config, restart), sigma0=opt.sigma0, seed=seed,
                               x0_range=tuple(opt.x0_range), growth_cma=config.growth.cma, step_size=opt.step_size,
                               top_directions=opt.top_directions, sigma_floor=config.growth.sigma_floor)
    return tree, space, optimizer, played.steps if played else 0
