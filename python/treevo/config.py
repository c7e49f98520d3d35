"""Experiment configs: one TOML file per experiment, ``--set section.key=value`` on top.

A config is a tree of frozen pydantic models, one per TOML section; each field's type, bounds and
description are the whole schema (docs/config.md is generated from them: ``treevo config --reference``).
Every key has a default, so a file only says what differs; unknown keys are errors (a typo must not
silently fall back to a default). Validation is strict (a TOML string is not a number, a bool is not
an integer), and pydantic's errors are reworded as a ConfigError naming the source (the file, or the
``--set`` override), the key, what was expected and what was found, with "did you mean" for near misses.
TOML has no null, so "no target" is written ``target = "none"``; in Python it is None.
"""

from __future__ import annotations

import difflib
import math
import numbers
import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Annotated, Any, Literal, Self, get_args, get_origin

import tomllib

import tomli_w
from pydantic import (AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, PlainSerializer, ValidationError,
                      WithJsonSchema, field_validator, model_validator)
from pydantic.fields import FieldInfo

__all__ = [
    "BudgetConfig", "Config", "ConfigError", "EnvConfig", "EvaluationConfig", "GrowthConfig", "OptimizerConfig",
    "TreeConfig", "apply_overrides", "config_from_dict", "config_to_dict", "dump_config", "load_config",
    "reference_markdown",
]

_INT64_MAX = 2**63 - 1  # TOML integers are 64-bit; a dumped config must stay valid TOML
_SEED_MAX = 2**32 - 1  # numpy's legacy seeding (used by cma) takes seeds below 2**32
# Sizes the run allocates up front (a population's weights, a generation's episode seeds), bounded so that a typo
# (10**7) is an error, not a MemoryError: 100,000 episodes per generation or per confirmation is days of stepping,
# beyond any real run (the thesis uses popsize 15, 3 episodes); a full tree of depth 9 (1023 nodes) has more
# weights than CMA-ES's covariance matrix fits in memory for most envs.
_SIZE_MAX = 100_000
_NODES_MAX = 1023


class ConfigError(ValueError):
    """An invalid config: the message names the source, the key, what was expected and what was found."""

    def __init__(self, message: str, *, source: str | None = None, key: str | None = None) -> None:
        super().__init__(f"{source}: {message}" if source else message)
        self.message = message
        self.source = source
        self.key = key

    def at(self, source: str) -> ConfigError:
        """The same error, attributed to ``source`` (a file path or a ``--set`` override)."""
        return ConfigError(self.message, source=source, key=self.key)


# --- value types: bounds and checks beyond pydantic's own --------------------------


def _check(ok: Any) -> Any:
    def check(value: Any) -> Any:
        if not ok(value):
            raise ValueError("invalid")  # reworded by _reword, from the field's type
        return value
    return AfterValidator(check)


_ODD = _check(lambda n: n % 2 == 1)
Int = Annotated[int, _check(lambda n: n <= _INT64_MAX)]  # not Field(le=...): a key's own le must win
Odd = Annotated[Int, _ODD]
Text = Annotated[str, _check(lambda s: s.encode("utf-8") is not None)]  # a lone surrogate cannot be written to TOML
Name = Annotated[Text, Field(min_length=1)]
Interval = Annotated[tuple[float, float], _check(lambda pair: pair[0] < pair[1])]
Target = Annotated[float | None, BeforeValidator(lambda v: None if isinstance(v, str) and v == "none" else v),
                   PlainSerializer(lambda v: "none" if v is None else v),  # TOML has no null
                   WithJsonSchema({"anyOf": [{"type": "number"}, {"const": "none"}, {"type": "null"}]})]


class _Model(BaseModel):
    """Strict, frozen, no unknown keys; a bad value raises ConfigError, not pydantic's ValidationError."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)

    if not TYPE_CHECKING:  # type checkers keep pydantic's signature, with each field's type
        def __init__(self, **data: Any) -> None:
            try:
                super().__init__(**data)
            except ValidationError as e:
                raise _reword(e, type(self), data) from None

    @model_validator(mode="before")
    @classmethod
    def _plain(cls, data: Any) -> Any:
        """numpy scalars (from a sweep script) as Python numbers, arrays (lists) as tuples."""
        def plain(v: Any) -> Any:  # (np.float32 is a float to pydantic already; np.bool_ is no Integral)
            if isinstance(v, (list, tuple)):
                return tuple(plain(x) for x in v)
            return int(v) if isinstance(v, numbers.Integral) and not isinstance(v, bool) else v
        return {k: plain(v) for k, v in data.items()} if isinstance(data, Mapping) else data

    def replace(self, **changes: Any) -> Self:
        """A copy with ``changes``, checked as a new config is (pydantic's model_copy checks nothing)."""
        return type(self)(**{**dict(self), **changes})


# --- the schema ----------------------------------------------------------------


class EnvConfig(_Model):
    """Which environment, and how a fitness evaluation plays it."""

    id: Name = Field("LunarLander-v3", description="Gymnasium environment id, or a native C++ env `treevo/...` "
        "(e.g. `treevo/CartPole-v1`), whose episodes run in C++ on every backend")
    max_steps: Int = Field(1000, ge=1, description="step limit per episode (or the env's own limit, if lower)")
    episodes: Int = Field(3, ge=1, le=_SIZE_MAX, description="episodes per fitness evaluation, whose mean return is "
        "the fitness; all individuals of a generation play the same episode seeds, new each generation")
    shaping: Literal["none", "bipedal", "clip"] = Field("none", description="fitness shaping, in training only (never "
        'in `treevo eval`): "none" (the plain episode return), "bipedal" (no -100 for a fall), "clip" (each reward '
        "clipped to [-1, 1]); C++ shapes, in native and Gymnasium episodes alike")
    reward_shift: float = Field(0.0, description="added to every step's reward in what the "
        "optimiser is told, nowhere else (the best, the target and confirmations keep the returns): ARS's shift, "
        "-1 on Hopper, Walker2d and Ant, takes away the bonus for staying alive, which otherwise pays a policy for "
        "standing still; 0 = none")


class TreeConfig(_Model):
    """The functions the tree is built from, and the tree it starts as."""

    leaf: Literal["constant", "linear", "perceptron"] = Field("perceptron", description='leaf function: "constant" '
        '(a fixed action), "linear" (W·x + b) or "perceptron" (logistic(W·x + b), the thesis)')
    split: Literal["linear", "axis"] = Field("linear", description='split that growth makes: "linear" (W·x + b >= 0, '
        'the thesis) or "axis" (one feature against a learned threshold, x[i] >= t, the feature drawn at random; '
        "`treevo show` prints rules such as `if angle >= 0.12:`)")
    box_leaves: Literal["centred", "unit"] = Field("centred", description="box actions: where a linear or constant "
        'leaf\'s output lands: "centred" (0 is the box\'s centre, [-1, 1] spans it) or "unit" ([0, 1] spans it, the '
        "thesis); perceptron leaves are always unit")
    nodes: Odd = Field(1, ge=1, description="nodes of the initial tree: 1 (a leaf, the thesis) or more, grown at "
        "random leaves before training, weights drawn from optimizer.x0_range (with growth.strategy = \"none\": a "
        "tree of fixed size); at most growth.max_nodes, and 1 with tree.init")
    init: Text = Field("", description="a policy file to continue from: its tree, and the optimiser starts at its "
        'weights (checked against the env, where the walker on its other course counts as the same, and the config); '
        '"" = a new tree. With optimizer.normalize_observations it '
        "first plays one generation's episodes to start the normaliser, so the search starts at the policy itself")
    keep_zeros: bool = Field(False, description="with tree.init and growth.strategy = \"none\": the input weights and "
        "biases that are 0 in the init policy stay 0, to re-train a `treevo simplify` result on the terms it kept")


class OptimizerConfig(_Model):
    """The black-box search over the tree's flat weight vector."""

    kind: Literal["cma", "ars", "rwg"] = Field("cma", description='"cma" (CMA-ES, the cma package), "ars" (augmented '
        'random search, antithetic pairs) or "rwg" (random weight guessing, the thesis\' Algorithm 1)')
    popsize: Int = Field(15, ge=2, le=_SIZE_MAX, description="individuals evaluated per generation (ARS: even, two "
        "per direction)")
    sigma0: float = Field(0.3, gt=0, description="CMA-ES's initial step size in weight units (the thesis: 0.3); "
        "ARS: the noise of its directions")
    step_size: float = Field(0.02, gt=0, description="ARS only: the learning rate of its update")
    top_directions: Int = Field(0, ge=0, description="ARS only: directions (best first) whose pairs make the update; "
        "0 = all (popsize / 2)")
    normalize_observations: bool = Field(False, description="the tree reads observations normalised by the running "
        "mean and std of all the population acted on, updated between generations; the saved policy has the "
        "normaliser folded into its weights, a plain tree that treevo-eval runs")
    x0_range: Interval = Field((-1.0, 1.0), description="[low, high]: initial weights are drawn uniformly from it "
        "(the thesis: [-1, 1])")
    restarts: Int = Field(0, ge=0, description="IPOP: times a search that stagnated (by the growth rule) and cannot "
        'grow (growth.strategy = "none", or at growth.max_nodes) starts over from the initial tree with fresh weights, '
        "normaliser and optimiser; with budget.confirm_mean the ended search is confirmed first (on target the run "
        "stops with it); 0 = none")
    restart_popsize: float = Field(2.0, ge=1, description="each restart multiplies popsize by this (ARS: rounded up "
        "to an even number)")


class GrowthConfig(_Model):
    """When and where the tree grows."""

    strategy: Literal["random", "most-activated", "failures", "none"] = Field("random", description="the leaf a "
        'growth splits: "random" (a walk from the root, the thesis), "most-activated" (where the best policy acts '
        'most), "failures" (where the worse half of failure_episodes acts most, the new split placed between their '
        "states and the others' there; linear or perceptron splits) or \"none\" (never grow)")
    cma: Literal["warm", "reset"] = Field("warm", description='on growth, carry the CMA-ES distribution over through '
        'the growth map ("warm": the best right after a growth is the best before it) or start a new search and a '
        'new best ("reset", the thesis)')
    failure_episodes: Int = Field(20, ge=2, le=_SIZE_MAX, description='with strategy = "failures": episodes the '
        "best policy plays before a growth, to find where it fails")
    failure_window: Int = Field(0, ge=0, le=_SIZE_MAX, description='with strategy = "failures": only the last this '
        "many states of each worse episode count as failing (the moments before a fall, on a task whose failures "
        "end the episode) and its earlier states join the others; 0 = the whole episode")
    sigma_floor: float = Field(0.0, ge=0, description='with cma = "warm": after a growth, CMA-ES\'s step size is at '
        "least this times optimizer.sigma0 (a stagnated search has often collapsed); 0 = as it was")
    stagnation_factor: float = Field(2.0, gt=0, description="grow (or restart) after this many generations without "
        "improvement per weight of the tree (the thesis: 2)")
    stagnation: Literal["best", "median"] = Field("best", description='what must improve: "best", the best fitness so '
        'far (the thesis; a noisy maximum that luck keeps raising), or "median", the population\'s median fitness '
        "averaged over stagnation_window generations, which luck hardly moves")
    stagnation_window: Int = Field(10, ge=1, description='with stagnation = "median": generations it is averaged over')
    max_nodes: Odd = Field(15, ge=1, le=_NODES_MAX, description="no growth beyond this many nodes (a full binary "
        "tree has 2k + 1)")


class BudgetConfig(_Model):
    """A run stops on a confirmed target, or at whichever limit comes first."""

    target: Target = Field(200.0, description='stop once a best reaches this fitness and passes its confirmation; '
        '"none" = no target (None in Python)')
    generations: Int = Field(1000, ge=1, description="generations in total, over all tree sizes and restarts")
    evaluations: Int = Field(0, ge=0, description="fitness evaluations in total; 0 = unlimited")
    env_steps: Int = Field(20_000_000, ge=0, description="environment steps in total; 0 = unlimited")
    seconds: float = Field(3600.0, ge=0, description="wall-clock seconds; 0 = unlimited")
    confirm_episodes: Int = Field(10, ge=0, le=_SIZE_MAX, description="fresh episodes a best that reached the "
        "target must reach it on too, else that score becomes its fitness (a few lucky episodes are no solution); 0 = no confirmation")
    confirm_stage: Int = Field(0, ge=0, description="episodes per stage of a confirmation: a candidate whose mean so "
        "far is below the target drops out after each stage, so a pass needs the target at every stage; 0 = one stage")
    confirm_mean: bool = Field(True, description="the optimiser's mean (CMA-ES's mean, ARS's theta: its estimate of "
        "the optimum, where a best sample is partly luck) plays each generation's episodes too (`centre` in "
        "metrics.jsonl) and is confirmed on target; a confirmation plays both and keeps the better (rwg: no mean)")
    confirm_best: bool = Field(True, description="the best sample triggers and plays confirmations; false = only the "
        "optimiser's mean does (needs confirm_mean): a best of many noisy samples passes now and then by luck")
    mean_average: float = Field(0.0, ge=0, lt=1, description="with confirm_mean: the mean that plays is an "
        "exponential moving average of the optimiser's mean (in tree weights) with this decay per generation "
        "(Polyak averaging; a growth or restart starts it afresh); 0 = the latest mean")


class RaceConfig(_Model):
    """A race of tree sizes by successive halving, so the size is searched like a hyperparameter (treevo.race)."""

    sizes: tuple[Odd, ...] = Field((), description="tree sizes that race (each the config with that tree.nodes, in "
        "RUN/sizes/nodes-N), at least two; the budgets are the race's totals; [] = no race, one run (and the other race "
        "keys are inert: read back as their defaults)")
    first_env_steps: Int = Field(500_000, ge=1, description="env steps each size trains to in the first rung")
    factor: float = Field(2.0, gt=1, description="each rung's env-step budget is this times the last one's")
    eta: Int = Field(2, ge=1, description="after each rung the best 1/eta of the sizes (by best fitness so far) go "
        "on, and the last one left trains to the end of the budget (successive halving); 1 = every size goes on, "
        "rung after rung (a round robin at doubling budgets)")


class EvaluationConfig(_Model):
    """Where fitness evaluations run; every backend gives the identical run for a seed."""

    backend: Literal["serial", "process", "ray"] = Field("process", description='"serial" (this process), "process" '
        '(a local process pool) or "ray" (Ray actors; `pip install .[ray]`); a `treevo/` env runs the population in '
        "C++ threads on every backend")
    workers: Int = Field(0, ge=0, le=1024, description="parallel workers (processes, Ray actors or C++ threads); "
        "0 = one per core")
    address: Text = Field("", description='with backend = "ray": an existing cluster\'s address; "" = a local Ray')


class Config(_Model):
    """A whole experiment: the top-level keys, then one table per section."""

    name: Name = Field("lunar_lander", description="label of the experiment; names its run folders "
        "(runs/NAME-YYYYmmdd-HHMMSS)")
    seed: Int = Field(0, ge=0, le=_SEED_MAX, description="master seed: every random choice of a run derives from it, "
        "so the same seed gives the same run")
    env: EnvConfig = EnvConfig()
    tree: TreeConfig = TreeConfig()
    optimizer: OptimizerConfig = OptimizerConfig()
    growth: GrowthConfig = GrowthConfig()
    budget: BudgetConfig = BudgetConfig()
    race: RaceConfig = RaceConfig()
    evaluation: EvaluationConfig = EvaluationConfig()

    @field_validator("race")
    @classmethod
    def _no_sizes_no_race(cls, race: RaceConfig) -> RaceConfig:
        """Without sizes the other race keys change nothing: defaults, so two configs that train alike are equal
        (a benchmark reads back a one-tree run of a config that races with race.sizes = [])."""
        return race if race.sizes else RaceConfig()

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        tree, growth, budget, opt = self.tree, self.growth, self.budget, self.optimizer
        # log form: restart_popsize ** restarts overflows a float long before it is compared
        if opt.restarts * math.log(opt.restart_popsize) > math.log(_SIZE_MAX / opt.popsize):
            raise ConfigError(f"optimizer.restarts: the last restart's population, popsize × restart_popsize ^ "
                              f"restarts, expected at most {_SIZE_MAX}, got {opt.popsize} × {opt.restart_popsize:g} ^ "
                              f"{opt.restarts}", key="optimizer.restarts")
        if tree.nodes > growth.max_nodes:
            raise ConfigError(f"tree.nodes: expected at most growth.max_nodes = {growth.max_nodes}, "
                              f"got {tree.nodes}", key="tree.nodes")
        if not budget.confirm_best and (not budget.confirm_mean or self.optimizer.kind == "rwg"):
            why = "rwg has no mean" if budget.confirm_mean else "got budget.confirm_mean = false"
            raise ConfigError(f"budget.confirm_best: false leaves the confirmation only the optimiser's mean; "
                              f"expected budget.confirm_mean = true and an optimizer with a mean, {why}",
                              key="budget.confirm_best")
        if tree.keep_zeros and (not tree.init or growth.strategy != "none"):
            why = "tree.init is empty" if not tree.init else f"growth.strategy = {growth.strategy!r}"
            raise ConfigError("tree.keep_zeros: keeps the zeros of a tree.init policy that does not grow; "
                              f"expected tree.init and growth.strategy = \"none\", got {why}", key="tree.keep_zeros")
        if growth.strategy == "failures" and tree.split == "axis":
            raise ConfigError('growth.strategy: "failures" places a hyperplane; expected tree.split = "linear", '
                              'got "axis"', key="growth.strategy")
        if tree.nodes > 1 and tree.init:
            raise ConfigError(f"tree.nodes: a tree.init policy brings its own tree; expected 1, got {tree.nodes}",
                              key="tree.nodes")
        if (sizes := self.race.sizes) and (len(set(sizes)) < 2 or len(set(sizes)) < len(sizes) or tree.init
                                           or min(sizes) < 1 or max(sizes) > growth.max_nodes):
            why = ("tree.init is set (it brings its own tree)" if tree.init else
                   f"growth.max_nodes = {growth.max_nodes}" if len(set(sizes)) == len(sizes) >= 2 else "")
            raise ConfigError(f"race.sizes: expected at least two different tree sizes from 1 to growth.max_nodes and "
                              f"no tree.init, got {list(sizes)}" + (f" with {why}" if why else ""), key="race.sizes")
        return self


_SECTIONS: dict[str, type[_Model]] = {k: f.annotation for k, f in Config.model_fields.items()  # type: ignore[misc]
                                      if isinstance(f.annotation, type) and issubclass(f.annotation, _Model)}
_SECTION_OF = {cls: name for name, cls in _SECTIONS.items()}
_TOP_KEYS = [k for k in Config.model_fields if k not in _SECTIONS]


# --- errors in treevo's words ----------------------------------------------------


def _show(value: Any) -> str:
    """A found value as the user wrote it in TOML, so 2 and 2.0 and "2" read differently."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, float):
        return repr(value)  # inf and nan print as TOML spells them
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "a table"
    return "nothing (None)" if value is None else str(value)


def _toml_string(s: str) -> str:
    """``s`` spelled as a TOML string, as dump_config writes it."""
    return tomli_w.dumps({"v": s}).removeprefix("v = ").removesuffix("\n")


def _expected(f: FieldInfo, value: Any = None) -> str:
    """What a key takes, as an error message (and docs/config.md) words it."""
    t, bound = f.annotation, {k: getattr(m, k) for m in f.metadata for k in ("ge", "gt", "le", "lt", "min_length")
                              if hasattr(m, k)}
    if get_origin(t) is Literal:
        return "one of " + ", ".join(_toml_string(c) for c in get_args(t))
    if t in _SECTION_OF:
        return f"a table [{_SECTION_OF[t]}]"
    if t is str:
        return "a non-empty string" if bound.get("min_length") else "a string"
    if t is bool:
        return "true or false"
    if t is int:
        kind = "an odd integer" if _ODD in f.metadata else "an integer"
        high = bound.get("le", _INT64_MAX)
        if high == _INT64_MAX and not (isinstance(value, int) and value > high):
            return f"{kind} >= {bound['ge']}"
        return f"{kind} from {bound['ge']} to {high}"
    if t is float:
        low = f" >= {bound['ge']:g}" if "ge" in bound else f" > {bound['gt']:g}" if "gt" in bound else ""
        return f"a finite number{low}" + (f" and < {bound['lt']:g}" if "lt" in bound else "")
    if type(None) in get_args(t):
        return 'a finite number, or "none" for no target'
    if get_origin(t) is tuple and get_args(t)[-1] is Ellipsis:
        return "a list of odd integers >= 1 (tree sizes)"
    return "two finite numbers [low, high] with low < high"


def _reword(error: ValidationError, cls: type[_Model], data: Mapping[str, Any]) -> ConfigError:
    """pydantic's first error (an unknown key before a bad value) as a ConfigError: key, expected, got."""
    errors = error.errors()
    first = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    if isinstance(cause := first.get("ctx", {}).get("error"), ConfigError):
        return cause  # a rule across sections (Config._consistent) words its own
    loc, section = [str(p) for p in first["loc"]], _SECTION_OF.get(cls)
    if cls is Config and len(loc) > 1:  # a key inside a section's table
        section, cls, data = loc[0], _SECTIONS[loc[0]], data[loc[0]]
        loc = loc[1:]
    key, dotted = loc[0], f"{section}.{loc[0]}" if section else loc[0]
    if first["type"] == "extra_forbidden":
        return _unknown(key, section, isinstance(first["input"], Mapping))
    f, value = cls.model_fields[key], data[key]
    choices = get_args(f.annotation) if get_origin(f.annotation) is Literal else ()
    close = difflib.get_close_matches(value, choices, n=1) if isinstance(value, str) else []
    hint = f" (did you mean {_toml_string(close[0])}?)" if close else ""
    return ConfigError(f"{dotted}: expected {_expected(f, value)}, got {_show(value)}{hint}", key=dotted)


def _unknown(key: str, section: str | None, is_table: bool) -> ConfigError:
    """An unknown key or section, with the closest valid name when there is one."""
    dotted = f"{section}.{key}" if section else key
    what = "unknown section" if section is None and is_table else "unknown key"
    if section is None:
        candidates = {**{k: k for k in _TOP_KEYS}, **{s: f"[{s}]" for s in _SECTIONS}}
        valid = f"valid top-level keys: {', '.join(_TOP_KEYS)}; sections: {', '.join(f'[{s}]' for s in _SECTIONS)}"
    else:
        candidates = {k: f"{section}.{k}" for k in _SECTIONS[section].model_fields}
        valid = f"valid keys in [{section}]: " + ", ".join(_SECTIONS[section].model_fields)
    # The right key in the wrong place beats a near miss: [env] popsize means optimizer.popsize.
    elsewhere = [f"{s}.{key}" for s, cls in _SECTIONS.items() if key in cls.model_fields and s != section]
    if section is not None and key in _TOP_KEYS:
        elsewhere.insert(0, f"{key} (a top-level key, above the first [section])")
    close = difflib.get_close_matches(key, list(candidates), n=1)
    if elsewhere or close:
        return ConfigError(f"{dotted}: {what}; did you mean {elsewhere[0] if elsewhere else candidates[close[0]]}?",
                           key=dotted)
    return ConfigError(f"{dotted}: {what}; {valid}", key=dotted)


# --- dict, TOML, files and overrides ---------------------------------------------


def config_from_dict(data: Mapping[str, Any], source: str) -> Config:
    """The checked Config for ``data`` (parsed TOML); ConfigError messages start with ``source``."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"expected a table of config sections, got {_show(data)}", source=source)
    try:
        return Config(**data)
    except ConfigError as e:
        raise e.at(source) from None


def config_to_dict(config: Config) -> dict[str, Any]:
    """Plain data, JSON- and TOML-ready: top-level keys, then one dict per section (no target: "none")."""
    return config.model_dump(mode="json")


def dump_config(config: Config) -> str:
    """TOML text for ``config`` that ``load_config`` reads back to an equal Config."""
    return tomli_w.dumps(config_to_dict(config))


def apply_overrides(config: Config, overrides: Sequence[str]) -> Config:
    """``config`` with each ``section.key=value`` (or top-level ``key=value``) applied in order, each checked."""
    if isinstance(overrides, str):
        raise TypeError("overrides is a sequence of 'section.key=value' strings, not one string")
    for text in overrides:
        source = f"--set {text}"
        key, sep, raw = (part.strip() for part in text.partition("="))
        if not sep or not key:
            raise ConfigError("expected section.key=value, e.g. optimizer.popsize=20", source=source)
        if key in _SECTIONS:
            example = f"{key}.{next(iter(_SECTIONS[key].model_fields))}=..."
            raise ConfigError(f"{key}: is a section; set one of its keys, e.g. {example}", source=source, key=key)
        try:
            parsed = tomllib.loads(f"v = {raw}")
            value = parsed["v"] if parsed.keys() == {"v"} else raw  # "1\nx = 2" is one value, not two keys
        except tomllib.TOMLDecodeError:
            value = raw  # a bare word: --set env.id=CartPole-v1
        section, dot, name = key.partition(".")
        f = (_SECTIONS[section].model_fields if section in _SECTIONS else Config.model_fields).get(name or section)
        if f and (f.annotation is str or get_origin(f.annotation) is Literal) and not isinstance(value, str):
            value = raw  # a string key takes the text as is: --set name=2024
        data = config_to_dict(config)  # unknown keys and sections are then found as in a file
        data[section] = {**(data[section] if section in _SECTIONS else {}), name: value} if dot else value
        config = config_from_dict(data, source)
    return config


def load_config(path: str | os.PathLike[str], overrides: Sequence[str] = ()) -> Config:
    """Read the TOML config at ``path``, then apply ``--set`` overrides; ConfigError on anything invalid."""
    source = os.fspath(path)
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except OSError as e:
        raise ConfigError(f"cannot read config file: {e.strerror or e}", source=source) from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"invalid TOML: not UTF-8 text (byte {e.start})", source=source) from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"invalid TOML: {e}", source=source) from None
    return apply_overrides(config_from_dict(data, source), overrides)


# --- the reference -----------------------------------------------------------------


def reference_markdown() -> str:
    """docs/config.md: every key of every section, with what it takes, its default and what it means."""
    defaults = config_to_dict(Config())
    lines = ["# Config reference", "",
             "<!-- Generated from python/treevo/config.py by `treevo config --reference > docs/config.md`. -->", "",
             "One TOML file per experiment (`configs/`); every key has a default, so a file only says what differs, "
             "and an unknown key is an error. `treevo train CONFIG --set section.key=value` overrides a key, "
             "`treevo config CONFIG` prints the config as resolved, `treevo config --schema` its JSON schema."]
    tables: list[tuple[str | None, type[_Model]]] = [(None, Config), *_SECTIONS.items()]
    for section, cls in tables:
        values = defaults[section] if section else defaults
        lines += ["", f"## [{section}]" if section else "## Top-level keys", "", (cls.__doc__ or "").strip(), "",
                  "| key | takes | default | meaning |", "| --- | --- | --- | --- |"]
        lines += [f"| `{key}` | {_expected(f)} | `{_show(values[key])}` | {f.description} |"
                  for key, f in cls.model_fields.items() if key not in _SECTIONS]
    return "\n".join(lines) + "\n"
