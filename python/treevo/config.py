"""Experiment configs: one TOML file per experiment, ``--set section.key=value`` on top.

A config is a tree of small frozen dataclasses, one per TOML section. Every key
has a default, so a file only says what differs; unknown keys are errors (a typo
must not silently fall back to a default). Values are checked when a dataclass
is built, so ``dataclasses.replace`` cannot produce an invalid config either;
``load_config`` and ``config_from_dict`` add the source (the file, or the
``--set`` override) to the message.

    name = "lunar_lander"
    seed = 0
    [env]        id, max_steps, episodes, shaping
    [tree]       leaf, split, box_leaves, nodes, init, keep_zeros
    [optimizer]  kind, popsize, sigma0, step_size, top_directions, normalize_observations, x0_range,
                 restarts, restart_popsize
    [growth]     strategy, cma, sigma_floor, stagnation_factor, stagnation, stagnation_window, max_nodes
    [budget]     target, generations, evaluations, env_steps, seconds
    [evaluation] backend, workers, address

TOML has no null, so "no target" is written ``target = "none"`` (the same word
the schema uses for ``shaping`` and ``growth.strategy``); in Python it is None.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, get_args

import tomllib

import tomli_w

__all__ = [
    "BudgetConfig",
    "Config",
    "ConfigError",
    "EnvConfig",
    "EvaluationConfig",
    "GrowthConfig",
    "OptimizerConfig",
    "TreeConfig",
    "apply_overrides",
    "config_from_dict",
    "config_to_dict",
    "dump_config",
    "load_config",
]

Shaping = Literal["none", "bipedal", "clip"]
LeafKind = Literal["constant", "linear", "perceptron"]
SplitKind = Literal["linear", "axis"]
BoxLeaves = Literal["centred", "unit"]
OptimizerKind = Literal["cma", "ars", "rwg"]
GrowthStrategy = Literal["random", "most-activated", "none"]
GrowthCma = Literal["warm", "reset"]
Stagnation = Literal["best", "median"]
Backend = Literal["serial", "process", "ray"]

_INT64_MAX = 2**63 - 1  # TOML integers are 64-bit; a dumped config must stay valid TOML
_SEED_MAX = 2**32 - 1  # numpy's legacy seeding (used by cma) takes seeds below 2**32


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


# --- value rules -------------------------------------------------------------


class _Invalid(Exception):
    """Raised by a rule: ``expected`` completes "expected ..., got VALUE"."""

    def __init__(self, expected: str, hint: str = "") -> None:
        super().__init__(expected)
        self.expected = expected
        self.hint = hint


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
    if value is None:
        return "nothing (None)"
    return str(value)


# Integral/Real so numpy scalars from a sweep script pass; bool is an int in Python, and no number here.
def _is_int(value: Any) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _finite_float(value: Any) -> float | None:
    """``value`` as a finite float, or None when it is not a finite number."""
    if not _is_number(value):
        return None
    try:
        x = float(value)
    except OverflowError:  # a huge int
        return None
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class _Int:
    low: int
    high: int = _INT64_MAX
    odd: bool = False

    def __call__(self, value: Any) -> int:
        ok = _is_int(value) and self.low <= value <= self.high and (not self.odd or value % 2 == 1)
        if not ok:
            kind = "an odd integer" if self.odd else "an integer"
            if self.high == _INT64_MAX and not (_is_int(value) and value > self.high):
                raise _Invalid(f"{kind} >= {self.low}")
            raise _Invalid(f"{kind} from {self.low} to {self.high}")
        return int(value)


@dataclass(frozen=True)
class _Float:
    low: float
    strict: bool  # low itself excluded
    below: float | None = None  # an upper bound, itself excluded

    def __call__(self, value: Any) -> float:
        x = _finite_float(value)
        if (x is None or x < self.low or (self.strict and x == self.low)
                or (self.below is not None and x >= self.below)):
            limit = "" if self.below is None else f" and < {self.below:g}"
            raise _Invalid(f"a finite number {'>' if self.strict else '>='} {self.low:g}{limit}")
        return x


@dataclass(frozen=True)
class _Str:
    nonempty: bool

    def __call__(self, value: Any) -> str:
        if not isinstance(value, str) or (self.nonempty and not value):
            raise _Invalid("a non-empty string" if self.nonempty else "a string")
        try:
            value.encode("utf-8")
        except UnicodeEncodeError:  # a lone surrogate cannot be written to a TOML file
            raise _Invalid("a string of valid Unicode") from None
        return value


@dataclass(frozen=True)
class _Choice:
    choices: tuple[str, ...]

    def __call__(self, value: Any) -> str:
        if not isinstance(value, str) or value not in self.choices:
            close = difflib.get_close_matches(value, self.choices, n=1) if isinstance(value, str) else []
            hint = f"did you mean {_toml_string(close[0])}?" if close else ""
            raise _Invalid("one of " + ", ".join(_toml_string(c) for c in self.choices), hint)
        return value


@dataclass(frozen=True)
class _Interval:
    def __call__(self, value: Any) -> tuple[float, float]:
        pair = tuple(_finite_float(v) for v in value) if isinstance(value, (list, tuple)) else ()
        if len(pair) != 2 or None in pair or not pair[0] < pair[1]:  # type: ignore[operator]
            raise _Invalid("two finite numbers [low, high] with low < high")
        return pair  # type: ignore[return-value]


@dataclass(frozen=True)
class _Bool:
    def __call__(self, value: Any) -> bool:
        if not isinstance(value, bool):
            raise _Invalid("true or false")
        return value


@dataclass(frozen=True)
class _OptionalTarget:
    def __call__(self, value: Any) -> float | None:
        if value is None or (isinstance(value, str) and value == "none"):
            return None
        x = _finite_float(value)
        if x is None:
            raise _Invalid('a finite number, or "none" for no target')
        return x


_TEXT_RULES = (_Str, _Choice)  # keys whose --set value is taken as text when it is not a TOML string


def _check(rule: Any, value: Any, key: str) -> Any:
    try:
        return rule(value)
    except _Invalid as e:
        hint = f" ({e.hint})" if e.hint else ""
        raise ConfigError(f"{key}: expected {e.expected}, got {_show(value)}{hint}", key=key) from None


# Field helpers: the default and the rule in one place, so the schema is the dataclasses.
def _int(default: int, low: int, high: int = _INT64_MAX, odd: bool = False) -> Any:
    return field(default=default, metadata={"rule": _Int(low, high, odd)})


def _float(default: float, low: float, strict: bool, below: float | None = None) -> Any:
    return field(default=default, metadata={"rule": _Float(low, strict, below)})


def _str(default: str, nonempty: bool = True) -> Any:
    return field(default=default, metadata={"rule": _Str(nonempty)})


def _bool(default: bool) -> Any:
    return field(default=default, metadata={"rule": _Bool()})


def _choice(default: str, kind: Any) -> Any:
    return field(default=default, metadata={"rule": _Choice(get_args(kind))})


class _Section:
    """Checks and normalises (int -> float, list -> tuple) every field when built."""

    section: ClassVar[str]

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = _check(f.metadata["rule"], getattr(self, f.name), f"{self.section}.{f.name}")
            object.__setattr__(self, f.name, value)


# --- the schema ----------------------------------------------------------------


@dataclass(frozen=True)
class EnvConfig(_Section):
    """[env]: which environment, and how a fitness evaluation runs it."""

    section: ClassVar[str] = "env"

    id: str = _str("LunarLander-v3")
    """Gymnasium environment id (any registered id, including the native ``treevo/`` ones)"""
    max_steps: int = _int(1000, 1)
    """step limit per episode: the episode is cut off after this many steps"""
    episodes: int = _int(3, 1)
    """episodes per fitness evaluation; every individual of a generation gets the same episode seeds"""
    shaping: str = _choice("none", Shaping)
    """named fitness-shaping hook: "bipedal" (no -100 for a fall), "clip" (each reward clipped to
    [-1, 1]); "none" keeps fitness the plain episode return"""


@dataclass(frozen=True)
class TreeConfig(_Section):
    """[tree]: the functions the tree is built from."""

    section: ClassVar[str] = "tree"

    leaf: str = _choice("perceptron", LeafKind)
    """leaf function: "constant", "linear" (W·x + b) or "perceptron" (logistic(W·x + b))"""
    split: str = _choice("linear", SplitKind)
    """split that growth creates: "linear" (a hyperplane, W x + b >= 0) or "axis" (one feature
    against a learned threshold, x[i] >= t; the feature drawn when the split is made)"""
    box_leaves: str = _choice("centred", BoxLeaves)
    """for box actions, where a linear or constant leaf's outputs land: "centred" (0 is the box's
    centre, [-1, 1] spans it) or "unit" ([0, 1] spans it, the thesis); perceptron leaves are unit"""
    nodes: int = _int(1, 1, odd=True)
    """nodes of the initial tree: 1 (a single leaf, the thesis) or more, grown at random
    leaves before training, every weight drawn from optimizer.x0_range (a fixed tree of this
    size with growth.strategy = "none")"""
    init: str = _str("", nonempty=False)
    """a policy file to start from (its tree and weights; CMA-ES starts at its weights):
    to continue from a trained policy. Empty: one leaf with weights drawn from optimizer.x0_range.
    With optimizer.normalize_observations the policy first plays one generation's episodes
    (popsize x env.episodes), whose observations start the normaliser, so the search starts at
    the policy itself"""
    keep_zeros: bool = _bool(False)
    """with tree.init: the terms (input weights and biases) that are 0 in its policy stay 0, so
    a simplified policy (treevo simplify) is re-trained on the terms it kept; needs
    growth.strategy = \"none\"."""


@dataclass(frozen=True)
class OptimizerConfig(_Section):
    """[optimizer]: the black-box search over the flat weight vector."""

    section: ClassVar[str] = "optimizer"

    kind: str = _choice("cma", OptimizerKind)
    """"cma" (CMA-ES through the cma package), "ars" (augmented random search) or "rwg"
    (random weight guessing, the thesis' Algorithm 1)"""
    popsize: int = _int(15, 2)
    """individuals evaluated per generation (ARS: an even number, two per direction)"""
    sigma0: float = _float(0.3, 0.0, strict=True)
    """initial CMA-ES step size, in weight units (the thesis: 0.3); ARS: the noise of its directions"""
    step_size: float = _float(0.02, 0.0, strict=True)
    """ARS only: the learning rate of its update"""
    top_directions: int = _int(0, 0)
    """ARS only: directions whose pairs make the update, the best first; 0 = all (popsize / 2)"""
    normalize_observations: bool = _bool(False)
    """search on observations normalised by their running mean and std (updated between
    generations, folded into the saved policy's weights)"""
    x0_range: tuple[float, float] = field(default=(-1.0, 1.0), metadata={"rule": _Interval()})
    """[low, high]: initial weights are drawn uniformly from this range (the thesis: [-1, 1])"""
    restarts: int = _int(0, 0)
    """times a search that stagnated (growth.stagnation_factor, growth.stagnation) and cannot
    grow (growth.strategy = "none", or growth.max_nodes reached) starts over: the initial tree,
    fresh weights from x0_range, a new optimiser; the run keeps its best policy (IPOP-CMA-ES)"""
    restart_popsize: float = _float(2.0, 1.0, strict=False)
    """each restart multiplies popsize by this (IPOP's 2; ARS: rounded up to an even number)"""


@dataclass(frozen=True)
class GrowthConfig(_Section):
    """[growth]: when and how the tree grows."""

    section: ClassVar[str] = "growth"

    strategy: str = _choice("random", GrowthStrategy)
    """leaf to split: "random" walk from the root (the thesis), "most-activated" leaf, or "none" (never grow)"""
    cma: str = _choice("warm", GrowthCma)
    """on growth, carry the CMA-ES distribution over through the growth map ("warm"),
    or start a new one ("reset", the thesis)"""
    sigma_floor: float = _float(0.0, 0.0, strict=False)
    """with cma = "warm": after a growth CMA-ES's step size is at least this times optimizer.sigma0
    (a search that stagnated has often collapsed); 0 keeps it as it was"""
    stagnation_factor: float = _float(2.0, 0.0, strict=True)
    """grow after this many generations without improvement per weight of the tree (the thesis: 2)"""
    stagnation: str = _choice("best", Stagnation)
    """what must improve: the "best" fitness so far (the thesis; a noisy maximum that luck
    keeps raising), or the population's "median" fitness averaged over the last
    stagnation_window generations, which luck hardly moves"""
    stagnation_window: int = _int(10, 1)
    """with stagnation = "median": generations the median is averaged over"""
    max_nodes: int = _int(15, 1, odd=True)
    """no growth beyond this many nodes; odd because a full binary tree has 2k + 1 nodes"""


@dataclass(frozen=True)
class BudgetConfig(_Section):
    """[budget]: a run stops at whichever of these comes first."""

    section: ClassVar[str] = "budget"

    target: float | None = field(default=200.0, metadata={"rule": _OptionalTarget()})
    """stop once the best fitness reaches this; None (``"none"`` in TOML) = no target"""
    generations: int = _int(1000, 1)
    """generations in total, over all tree sizes"""
    evaluations: int = _int(0, 0)
    """fitness evaluations in total; 0 = unlimited"""
    env_steps: int = _int(20_000_000, 0)
    """environment steps in total; 0 = unlimited"""
    seconds: float = _float(3600.0, 0.0, strict=False)
    """wall-clock seconds; 0 = unlimited"""
    confirm_episodes: int = _int(10, 0)
    """fresh episodes a best that reached the target must reach it on too (a few lucky
    episodes are not a solution); 0 = stop on the first best that reaches the target"""
    confirm_stage: int = _int(0, 0)
    """episodes per stage of a confirmation: after each stage but the last, a candidate
    whose mean so far is below the target drops out, so a clearly short policy costs one
    stage and a pass needs the target at every stage; 0 = all confirm_episodes at once"""
    confirm_mean: bool = _bool(True)
    """the confirmation plays the optimiser's mean too (CMA-ES's mean, ARS's theta: its
    estimate of the optimum, where the best sample is partly luck) and keeps the better"""
    confirm_best: bool = _bool(True)
    """the confirmation plays the best sample; false = only the optimiser's mean (needs
    confirm_mean), which alone can trigger one: a best of many noisy samples, tested again
    every generation, passes now and then by luck"""
    mean_average: float = _float(0.0, 0.0, strict=False, below=1.0)
    """with confirm_mean, the mean that plays is an exponential moving average of the
    optimiser's mean (as tree weights) over generations, with this decay per generation
    (Polyak averaging: an iterate's step-to-step noise averages out); 0 = the latest mean"""


@dataclass(frozen=True)
class EvaluationConfig(_Section):
    """[evaluation]: where fitness evaluations run; results do not depend on it."""

    section: ClassVar[str] = "evaluation"

    backend: str = _choice("process", Backend)
    """"serial" (in this process), "process" (a local process pool) or "ray" (a cluster)"""
    workers: int = _int(0, 0, 1024)
    """parallel workers; 0 = one per core"""
    address: str = _str("", nonempty=False)
    """Ray cluster address; "" = start Ray locally"""


def _section_field(cls: type) -> Any:
    return field(default_factory=cls, metadata={"section": cls})


@dataclass(frozen=True)
class Config:
    """A whole experiment: top-level ``name`` and ``seed``, then one dataclass per section."""

    name: str = _str("lunar_lander")
    """label of the experiment, used to name its runs"""
    seed: int = _int(0, 0, _SEED_MAX)
    """master seed: a run's randomness derives from it, so the same seed gives the same run"""
    env: EnvConfig = _section_field(EnvConfig)
    tree: TreeConfig = _section_field(TreeConfig)
    optimizer: OptimizerConfig = _section_field(OptimizerConfig)
    growth: GrowthConfig = _section_field(GrowthConfig)
    budget: BudgetConfig = _section_field(BudgetConfig)
    evaluation: EvaluationConfig = _section_field(EvaluationConfig)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if "section" in f.metadata:
                if not isinstance(value, f.metadata["section"]):
                    expected = f.metadata["section"].__name__
                    raise ConfigError(f"{f.name}: expected a {expected}, got {value!r}", key=f.name)
            else:
                object.__setattr__(self, f.name, _check(f.metadata["rule"], value, f.name))
        if self.tree.nodes > self.growth.max_nodes:
            raise ConfigError(f"tree.nodes: expected at most growth.max_nodes = {self.growth.max_nodes}, "
                              f"got {self.tree.nodes}", key="tree.nodes")
        if not self.budget.confirm_best and (not self.budget.confirm_mean or self.optimizer.kind == "rwg"):
            why = "rwg has no mean" if self.budget.confirm_mean else "got budget.confirm_mean = false"
            raise ConfigError(f"budget.confirm_best: false leaves the confirmation only the optimiser's mean; "
                              f"expected budget.confirm_mean = true and an optimizer with a mean, {why}",
                              key="budget.confirm_best")
        if self.tree.keep_zeros and (not self.tree.init or self.growth.strategy != "none"):
            why = "tree.init is empty" if not self.tree.init else f"growth.strategy = {self.growth.strategy!r}"
            raise ConfigError("tree.keep_zeros: keeps the zeros of a tree.init policy that does not grow; "
                              f"expected tree.init and growth.strategy = \"none\", got {why}", key="tree.keep_zeros")
        if self.tree.nodes > 1 and self.tree.init:
            raise ConfigError("tree.nodes: a tree.init policy brings its own tree; expected 1, "
                              f"got {self.tree.nodes}", key="tree.nodes")

    @classmethod
    def default(cls) -> Config:
        """The config with every key at its default (the thesis' LunarLander experiment, docs/design.md "Configs")."""
        return cls()


_TOP_KEYS: dict[str, dataclasses.Field[Any]] = {
    f.name: f for f in dataclasses.fields(Config) if "section" not in f.metadata
}
_SECTIONS: dict[str, type] = {
    f.name: f.metadata["section"] for f in dataclasses.fields(Config) if "section" in f.metadata
}
_SECTION_KEYS: dict[str, dict[str, dataclasses.Field[Any]]] = {
    name: {f.name: f for f in dataclasses.fields(cls)} for name, cls in _SECTIONS.items()
}
assert all(cls.section == name for name, cls in _SECTIONS.items())  # type: ignore[attr-defined]


# --- unknown names -------------------------------------------------------------


def _unknown(key: str, section: str | None, is_table: bool) -> ConfigError:
    """An unknown key or section, with the closest valid name when there is one."""
    dotted = f"{section}.{key}" if section else key
    what = "unknown section" if section is None and is_table else "unknown key"
    if section is None:
        candidates = {**{k: k for k in _TOP_KEYS}, **{s: f"[{s}]" for s in _SECTIONS}}
        valid = f"valid top-level keys: {', '.join(_TOP_KEYS)}; sections: {', '.join(candidates[s] for s in _SECTIONS)}"
    else:
        candidates = {k: f"{section}.{k}" for k in _SECTION_KEYS[section]}
        valid = f"valid keys in [{section}]: " + ", ".join(_SECTION_KEYS[section])
    # The right key in the wrong place beats a near miss: [env] popsize means optimizer.popsize.
    elsewhere = [f"{s}.{key}" for s, keys in _SECTION_KEYS.items() if key in keys and s != section]
    if section is not None and key in _TOP_KEYS:
        elsewhere.insert(0, f"{key} (a top-level key, above the first [section])")
    close = difflib.get_close_matches(key, list(candidates), n=1)
    if elsewhere or close:
        suggestion = elsewhere[0] if elsewhere else candidates[close[0]]
        return ConfigError(f"{dotted}: {what}; did you mean {suggestion}?", key=dotted)
    return ConfigError(f"{dotted}: {what}; {valid}", key=dotted)


# --- dict <-> Config -----------------------------------------------------------


def config_from_dict(data: Mapping[str, Any], source: str) -> Config:
    """The checked Config for ``data`` (parsed TOML); ConfigError messages start with ``source``."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"expected a table of config sections, got {_show(data)}", source=source)
    top: dict[str, Any] = {}
    sections: dict[str, Mapping[str, Any]] = {}
    for key, value in data.items():
        if key in _TOP_KEYS:
            top[key] = value
        elif key in _SECTIONS:
            if not isinstance(value, Mapping):
                raise ConfigError(f"{key}: expected a table [{key}], got {_show(value)}", source=source, key=key)
            for sub in value:
                if sub not in _SECTION_KEYS[key]:
                    raise _unknown(str(sub), key, isinstance(value[sub], Mapping)).at(source)
            sections[key] = value
        else:
            raise _unknown(str(key), None, isinstance(value, Mapping)).at(source)
    try:
        built = {name: cls(**sections.get(name, {})) for name, cls in _SECTIONS.items()}
        return Config(**top, **built)
    except ConfigError as e:
        raise e.at(source) from None


def config_to_dict(config: Config) -> dict[str, Any]:
    """Plain data (JSON- and TOML-ready apart from a None target): top-level keys, then one dict per section."""
    out: dict[str, Any] = {k: getattr(config, k) for k in _TOP_KEYS}
    for name in _SECTIONS:
        section = getattr(config, name)
        values = {k: getattr(section, k) for k in _SECTION_KEYS[name]}
        out[name] = {k: list(v) if isinstance(v, tuple) else v for k, v in values.items()}
    return out


# --- TOML writing --------------------------------------------------------------


def _toml_string(s: str) -> str:
    """``s`` spelled as a TOML string, as dump_config writes it (for messages)."""
    return tomli_w.dumps({"v": s}).removeprefix("v = ").removesuffix("\n")


def dump_config(config: Config) -> str:
    """TOML text for ``config`` that ``load_config`` reads back to an equal Config."""
    data = config_to_dict(config)
    for name in _SECTIONS:  # TOML has no null: only target is optional, written "none"
        data[name] = {k: "none" if v is None else v for k, v in data[name].items()}
    return tomli_w.dumps(data)


# --- files and overrides -------------------------------------------------------


def _parse_override(text: str) -> tuple[str | None, str, Any]:
    """``section.key=value`` (or top-level ``name=value``) as (section or None, key, value)."""
    source = f"--set {text}"
    key, sep, raw = text.partition("=")
    key, raw = key.strip(), raw.strip()
    if not sep or not key:
        raise ConfigError("expected section.key=value, e.g. optimizer.popsize=20", source=source)
    parts = key.split(".")
    if len(parts) == 1:
        if key in _SECTIONS:
            example = f"{key}.{next(iter(_SECTION_KEYS[key]))}=..."
            raise ConfigError(f"{key}: is a section; set one of its keys, e.g. {example}", source=source, key=key)
        if key not in _TOP_KEYS:
            raise _unknown(key, None, False).at(source)
        section, name, rule = None, key, _TOP_KEYS[key].metadata["rule"]
    elif len(parts) == 2 and parts[0] in _SECTIONS:
        section, name = parts
        if name not in _SECTION_KEYS[section]:
            raise _unknown(name, section, False).at(source)
        rule = _SECTION_KEYS[section][name].metadata["rule"]
    elif parts[0] in _SECTIONS:
        raise _unknown(".".join(parts[1:]), parts[0], False).at(source)
    else:
        raise _unknown(parts[0], None, True).at(source)
    try:
        parsed = tomllib.loads(f"v = {raw}")
        value = parsed["v"] if parsed.keys() == {"v"} else raw  # "1\nx = 2" is one value, not two keys
    except tomllib.TOMLDecodeError:
        value = raw  # a bare word: --set env.id=CartPole-v1
    if isinstance(rule, _TEXT_RULES) and not isinstance(value, str):
        value = raw  # a string key takes the text as is: --set name=2024
    return section, name, value


def apply_overrides(config: Config, overrides: Sequence[str]) -> Config:
    """``config`` with each ``section.key=value`` applied in order (a later one wins), each checked."""
    if isinstance(overrides, str):
        raise TypeError("overrides is a sequence of 'section.key=value' strings, not one string")
    for text in overrides:
        section, key, value = _parse_override(text)
        try:
            if section is None:
                config = dataclasses.replace(config, **{key: value})
            else:
                updated = dataclasses.replace(getattr(config, section), **{key: value})
                config = dataclasses.replace(config, **{section: updated})
        except ConfigError as e:
            raise e.at(f"--set {text}") from None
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
