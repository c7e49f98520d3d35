"""Experiment configs: defaults, the shipped files, every kind of error, overrides, TOML round trips."""

import json
import tomllib
from pathlib import Path

import gymnasium as gym
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from treevo.config import (
    BudgetConfig,
    Config,
    ConfigError,
    EnvConfig,
    EvaluationConfig,
    GrowthConfig,
    OptimizerConfig,
    TreeConfig,
    apply_overrides,
    config_from_dict,
    config_to_dict,
    dump_config,
    load_config,
    reference_markdown,
)
from treevo.cli import main
from treevo.policy import Policy

REPO = Path(__file__).resolve().parents[2]
CONFIGS = REPO / "configs"
COMMITTED = sorted(CONFIGS.glob("*.toml")) + sorted(REPO.glob("results/**/config.toml"))


def write(tmp_path, text, name="x.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def error_for(tmp_path, text, overrides=()):
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as info:
        load_config(path, overrides)
    return str(path), str(info.value)


# --- defaults ------------------------------------------------------------------


def test_empty_file_gives_the_documented_defaults(tmp_path):
    config = load_config(write(tmp_path, ""))
    assert config == Config()
    assert config_to_dict(config) == {
        "name": "lunar_lander",
        "seed": 0,
        "env": {"id": "LunarLander-v3", "max_steps": 1000, "episodes": 3, "shaping": "none",
                "reward_shift": 0.0},
        "tree": {"leaf": "perceptron", "split": "linear", "box_leaves": "centred", "nodes": 1, "init": "",
                 "keep_zeros": False},
        "optimizer": {"kind": "cma", "popsize": 15, "sigma0": 0.3, "step_size": 0.02, "top_directions": 0,
                      "normalize_observations": False, "x0_range": [-1.0, 1.0], "restarts": 0,
                      "restart_popsize": 2.0},
        "growth": {"strategy": "random", "cma": "warm", "failure_episodes": 20, "failure_window": 0,
                   "sigma_floor": 0.0, "stagnation_factor": 2.0, "stagnation": "best", "stagnation_window": 10, "max_nodes": 15},
        "budget": {"target": 200.0, "generations": 1000, "evaluations": 0, "env_steps": 20_000_000, "seconds": 3600.0,
                   "confirm_episodes": 10, "confirm_stage": 0, "confirm_mean": True, "confirm_best": True,
                   "mean_average": 0.0},
        "race": {"sizes": [], "first_env_steps": 500_000, "factor": 2.0, "eta": 2},
        "evaluation": {"backend": "process", "workers": 0, "address": ""},
    }
    assert type(config.budget.seconds) is float and type(config.optimizer.popsize) is int


def test_a_partial_file_keeps_defaults_for_the_rest(tmp_path):
    config = load_config(write(tmp_path, 'seed = 4\n[optimizer]\npopsize = 20\n'))
    assert config == Config().replace(seed=4, optimizer=OptimizerConfig().replace(popsize=20))


def test_race_keys_without_sizes_are_inert_so_configs_that_train_alike_are_equal(tmp_path):
    quiet = load_config(write(tmp_path, "[race]\neta = 1\nfactor = 3.0\nfirst_env_steps = 7\n"))
    assert quiet == Config() and config_to_dict(quiet)["race"] == config_to_dict(Config())["race"]
    racing = load_config(write(tmp_path, "[race]\nsizes = [1, 3]\neta = 1\n"))
    assert racing.race.eta == 1 and racing != load_config(write(tmp_path, "[race]\nsizes = [1, 3]\n"))
    error_for(tmp_path, "[race]\neta = 0\n")  # an inert key is still checked


def test_the_design_doc_example_loads(tmp_path):
    # Every default spelled out, with an int `seconds = 3600` and `20_000_000`.
    text = """
name = "lunar_lander"
seed = 0
[env]
id = "LunarLander-v3"
max_steps = 1000
episodes = 3
[tree]
leaf = "perceptron"
split = "linear"
[optimizer]
kind = "cma"
popsize = 15
sigma0 = 0.3
x0_range = [-1.0, 1.0]
[growth]
strategy = "random"
cma = "warm"
stagnation_factor = 2.0
max_nodes = 15
[budget]
target = 200.0
generations = 1000
env_steps = 20_000_000
seconds = 3600
[evaluation]
backend = "process"
workers = 0
"""
    assert load_config(write(tmp_path, text)) == Config()


# --- the shipped configs ---------------------------------------------------------


def test_shipped_configs_are_all_tested():
    shipped = sorted(p.name for p in CONFIGS.glob("*.toml"))
    assert shipped == ["acrobot.toml", "ant.toml", "bipedal_walker.toml", "bipedal_walker_hardcore.toml",
                       "cartpole.toml", "cartpole_native.toml", "cartpole_swingup.toml", "half_cheetah.toml",
                       "hopper.toml", "lunar_lander.toml", "lunar_lander_axis.toml",
                       "lunar_lander_axis_distilled.toml", "lunar_lander_continuous.toml", "mountain_car.toml",
                       "mountain_car_100.toml", "mountain_car_continuous.toml", "pendulum.toml", "swimmer.toml",
                       "walker2d.toml"]


MUJOCO = ["swimmer", "hopper", "half_cheetah", "walker2d", "ant"]


@pytest.mark.parametrize("name", MUJOCO)
def test_mujoco_configs_train_a_linear_leaf_on_the_native_twin(name):
    config = load_config(CONFIGS / f"{name}.toml")
    assert config.tree.leaf == "linear" and config.env.id.startswith("treevo/") and config.budget.target > 0
    assert config.env.episodes == 1 and config.optimizer.normalize_observations


@pytest.mark.parametrize("path", COMMITTED, ids=[str(p.relative_to(REPO)) for p in COMMITTED])
def test_every_committed_config_loads_and_round_trips(path):
    config = load_config(path)
    assert config_from_dict(tomllib.loads(dump_config(config)), "dump") == config


def test_lunar_lander_axis_config_grows_readable_trees():
    config = load_config(CONFIGS / "lunar_lander_axis.toml")
    assert (config.tree.split, config.tree.leaf) == ("axis", "constant")
    assert config.optimizer.normalize_observations and config.growth.strategy == "most-activated"


def test_lunar_lander_axis_distilled_config_retrains_its_committed_distilled_tree(monkeypatch):
    monkeypatch.chdir(CONFIGS.parent)  # tree.init is a path from the repository root
    config = load_config(CONFIGS / "lunar_lander_axis_distilled.toml")
    init = Policy.load(config.tree.init)
    assert (config.tree.split, config.tree.leaf, config.growth.strategy) == ("axis", "constant", "none")
    assert init.tree.split == "axis" and init.tree.num_nodes <= config.growth.max_nodes
    def functions(node):
        return {node["function"]} | set().union(*(functions(node[k]) for k in ("left", "right") if k in node))

    assert functions(init.tree.to_dict()) == {"axis", "constant"}
    assert config.budget.seconds == 0 and config.budget.generations > 0  # a budget that repeats


def test_lunar_lander_config_is_the_defaults_with_restarts_on_one_leaf_and_a_staged_confirmation():
    config = load_config(CONFIGS / "lunar_lander.toml")
    assert config == Config().replace(
        optimizer=OptimizerConfig().replace(restarts=9),
        growth=GrowthConfig().replace(strategy="none", stagnation="median", stagnation_factor=1.0),
        budget=BudgetConfig().replace(target=260.0, confirm_episodes=200, confirm_stage=10))


def test_bipedal_walker_config():
    config = load_config(CONFIGS / "bipedal_walker.toml")
    assert config.name == "bipedal_walker"
    assert config.env == EnvConfig(id="treevo/BipedalWalker-v3", max_steps=1600, episodes=1, shaping="clip")
    assert (config.tree.leaf, config.tree.box_leaves) == ("linear", "centred")
    assert (config.optimizer.kind, config.optimizer.popsize, config.optimizer.normalize_observations) == ("ars", 16, True)
    budget = config.budget
    assert (budget.target, budget.confirm_episodes, budget.confirm_stage, budget.seconds) == (310.0, 50, 10, 900.0)
    assert (budget.mean_average, budget.confirm_best) == (0.97, False)


def test_bipedal_walker_hardcore_config_continues_the_normal_courses_walker(monkeypatch):
    from treevo.search import initial_tree

    config = load_config(CONFIGS / "bipedal_walker_hardcore.toml")
    walker = load_config(CONFIGS / "bipedal_walker.toml")
    assert config.env == walker.env.replace(id="treevo/BipedalWalkerHardcore-v3", max_steps=2000)
    assert config.optimizer.replace(x0_range=walker.optimizer.x0_range) == walker.optimizer
    assert (config.budget.target, config.budget.seconds, config.evaluation.workers) == (300.0, 2400.0, 1)
    monkeypatch.chdir(REPO)  # tree.init is relative to the repository
    committed = Policy.load(config.tree.init)
    assert committed.env_id == "treevo/BipedalWalker-v3"  # the other course's policy is taken: the same walker
    assert initial_tree(config, 24, 4).to_dict() == committed.tree.to_dict()


@pytest.mark.parametrize("name, target", [("acrobot", -100.0), ("mountain_car", -110.0), ("mountain_car_100", -100.0),
                                          ("mountain_car_continuous", 90.0), ("pendulum", -145.0)])
def test_structure_suite_configs_are_native_with_restarts_and_a_staged_confirmation(name, target):
    # benchmarks/structure.py compares methods as overrides of these; where Gymnasium registers a
    # threshold, the target is it or, named so, stricter (Pendulum has none: -145 in training, see the file).
    config = load_config(CONFIGS / f"{name}.toml")
    spec = gym.spec(config.env.id)
    assert config.env.id.startswith("treevo/") and config.env.max_steps == spec.max_episode_steps
    registered = spec.reward_threshold or target
    assert config.budget.target == target and (target == registered or target > registered == -110.0)
    assert config.budget.confirm_episodes >= 30 and config.budget.confirm_stage == 10
    assert config.optimizer.restarts == 9 and config.growth.max_nodes == 15
    # the MountainCars' velocity is too small a number for raw weights to read (every pilot run scored -200)
    assert config.optimizer.normalize_observations == name.startswith("mountain_car")


def test_cartpole_config_is_small_and_serial():
    config = load_config(CONFIGS / "cartpole.toml")
    assert config.name == "cartpole"
    assert config.env == EnvConfig(id="CartPole-v1", max_steps=500, episodes=2)
    assert config.optimizer.popsize == 8
    assert (config.budget.target, config.budget.generations, config.budget.seconds) == (475.0, 50, 120.0)
    assert config.evaluation.backend == "serial"


# --- value errors ------------------------------------------------------------------

BAD_VALUES = [
    # (TOML, key, expected, found)
    ("name = 3", "name", "a non-empty string", "3"),
    ('name = ""', "name", "a non-empty string", '""'),
    ("seed = -1", "seed", "an integer from 0 to 4294967295", "-1"),
    ("seed = 1.5", "seed", "an integer from 0 to 4294967295", "1.5"),
    ("seed = 4294967296", "seed", "an integer from 0 to 4294967295", "4294967296"),
    ("seed = true", "seed", "an integer from 0 to 4294967295", "true"),
    ('[env]\nid = ""', "env.id", "a non-empty string", '""'),
    ("[env]\nid = 1", "env.id", "a non-empty string", "1"),
    ("[env]\nmax_steps = 0", "env.max_steps", "an integer >= 1", "0"),
    ("[env]\nepisodes = 0", "env.episodes", "an integer from 1 to 100000", "0"),
    ('[env]\nshaping = "lunar"', "env.shaping", 'one of "none", "bipedal", "clip"', '"lunar"'),
    ('[tree]\nleaf = "tanh"', "tree.leaf", 'one of "constant", "linear", "perceptron"', '"tanh"'),
    ('[tree]\nsplit = "perceptron"', "tree.split", 'one of "linear"', '"perceptron"'),
    ('[optimizer]\nkind = "adam"', "optimizer.kind", 'one of "cma", "ars", "rwg"', '"adam"'),
    ("[optimizer]\npopsize = 1", "optimizer.popsize", "an integer from 2 to 100000", "1"),
    ("[optimizer]\npopsize = 15.0", "optimizer.popsize", "an integer from 2 to 100000", "15.0"),
    ("[optimizer]\npopsize = true", "optimizer.popsize", "an integer from 2 to 100000", "true"),
    ('[optimizer]\npopsize = "15"', "optimizer.popsize", "an integer from 2 to 100000", '"15"'),
    ("[optimizer]\npopsize = 9223372036854775808", "optimizer.popsize", "an integer from 2 to 100000",
     "9223372036854775808"),
    ("[optimizer]\npopsize = 10000000", "optimizer.popsize", "an integer from 2 to 100000", "10000000"),
    ("[env]\nepisodes = 1000000000", "env.episodes", "an integer from 1 to 100000", "1000000000"),
    ("[budget]\nconfirm_episodes = 1000000000", "budget.confirm_episodes", "an integer from 0 to 100000",
     "1000000000"),
    ("[growth]\nmax_nodes = 1000001", "growth.max_nodes", "an odd integer from 1 to 1023", "1000001"),
    ("[optimizer]\nsigma0 = 0", "optimizer.sigma0", "a finite number > 0", "0"),
    ("[optimizer]\nsigma0 = -0.1", "optimizer.sigma0", "a finite number > 0", "-0.1"),
    ("[optimizer]\nsigma0 = true", "optimizer.sigma0", "a finite number > 0", "true"),
    ("[optimizer]\nsigma0 = inf", "optimizer.sigma0", "a finite number > 0", "inf"),
    ("[optimizer]\nsigma0 = nan", "optimizer.sigma0", "a finite number > 0", "nan"),
    ("[env]\nreward_shift = inf", "env.reward_shift", "a finite number", "inf"),  # unbounded: no "> 0"
    ("[env]\nreward_shift = \"-1\"", "env.reward_shift", "a finite number", "\"-1\""),
    ("[optimizer]\nx0_range = [1.0, -1.0]", "optimizer.x0_range", "[low, high] with low < high", "[1.0, -1.0]"),
    ("[optimizer]\nx0_range = [1.0, 1.0]", "optimizer.x0_range", "[low, high] with low < high", "[1.0, 1.0]"),
    ("[optimizer]\nx0_range = [0.0]", "optimizer.x0_range", "two finite numbers", "[0.0]"),
    ("[optimizer]\nx0_range = [-1.0, 0.0, 1.0]", "optimizer.x0_range", "two finite numbers", "[-1.0, 0.0, 1.0]"),
    ('[optimizer]\nx0_range = [0.0, "1"]', "optimizer.x0_range", "two finite numbers", '[0.0, "1"]'),
    ("[optimizer]\nx0_range = [false, true]", "optimizer.x0_range", "two finite numbers", "[false, true]"),
    ("[optimizer]\nx0_range = 1.0", "optimizer.x0_range", "two finite numbers", "1.0"),
    ("[optimizer]\nrestarts = -1", "optimizer.restarts", "an integer >= 0", "-1"),
    ("[optimizer]\nrestart_popsize = 0.5", "optimizer.restart_popsize", "a finite number >= 1", "0.5"),
    ('[growth]\nstrategy = "biggest"', "growth.strategy", 'one of "random", "most-activated", "failures", "none"', '"biggest"'),
    ('[growth]\ncma = "cold"', "growth.cma", 'one of "warm", "reset"', '"cold"'),
    ("[growth]\nstagnation_factor = 0.0", "growth.stagnation_factor", "a finite number > 0", "0.0"),
    ("[growth]\nmax_nodes = 4", "growth.max_nodes", "an odd integer from 1 to 1023", "4"),
    ("[growth]\nmax_nodes = -1", "growth.max_nodes", "an odd integer from 1 to 1023", "-1"),
    ('[budget]\ntarget = "high"', "budget.target", 'a finite number, or "none" for no target', '"high"'),
    ("[budget]\ntarget = true", "budget.target", 'a finite number, or "none" for no target', "true"),
    ("[budget]\ntarget = inf", "budget.target", 'a finite number, or "none" for no target', "inf"),
    ("[budget]\ngenerations = 0", "budget.generations", "an integer >= 1", "0"),
    ("[budget]\nevaluations = -1", "budget.evaluations", "an integer >= 0", "-1"),
    ("[budget]\nenv_steps = 1e6", "budget.env_steps", "an integer >= 0", "1000000.0"),
    ("[budget]\nseconds = -1.0", "budget.seconds", "a finite number >= 0", "-1.0"),
    ('[budget]\nseconds = "1h"', "budget.seconds", "a finite number >= 0", '"1h"'),
    ("[budget]\nmean_average = 1.0", "budget.mean_average", "a finite number >= 0 and < 1", "1.0"),
    ("[budget]\nmean_average = -0.1", "budget.mean_average", "a finite number >= 0 and < 1", "-0.1"),
    ('[evaluation]\nbackend = "threads"', "evaluation.backend", 'one of "serial", "process", "ray"', '"threads"'),
    ("[evaluation]\nworkers = -1", "evaluation.workers", "an integer from 0 to 1024", "-1"),
    ("[evaluation]\nworkers = 100000", "evaluation.workers", "an integer from 0 to 1024", "100000"),
    ("[evaluation]\naddress = 6379", "evaluation.address", "a string", "6379"),
    ("[tree.leaf]\nkind = 1", "tree.leaf", "one of", "a table"),
]


@pytest.mark.parametrize(("text", "key", "expected", "found"), BAD_VALUES, ids=[f"{c[1]}={c[3]}" for c in BAD_VALUES])
def test_a_bad_value_names_file_key_expected_and_found(tmp_path, text, key, expected, found):
    path, message = error_for(tmp_path, text)
    head, _, rest = message.partition(": ")
    assert head == path
    assert rest.startswith(f"{key}: expected ")
    assert expected in rest
    assert rest.endswith(f", got {found}")


def test_messages_read_exactly_as_documented(tmp_path):
    path, message = error_for(tmp_path, "[optimizer]\npopsize = 1\n")
    assert message == f"{path}: optimizer.popsize: expected an integer from 2 to 100000, got 1"
    path, message = error_for(tmp_path, '[optimizer]\nkind = "adam"\n')
    assert message == f'{path}: optimizer.kind: expected one of "cma", "ars", "rwg", got "adam"'


def test_a_near_miss_choice_is_suggested(tmp_path):
    _, message = error_for(tmp_path, '[growth]\nstrategy = "most_activated"\n')
    assert message.endswith('got "most_activated" (did you mean "most-activated"?)')


def test_the_error_carries_source_and_key(tmp_path):
    path = write(tmp_path, "[env]\nepisodes = 0\n")
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert (info.value.source, info.value.key) == (str(path), "env.episodes")
    assert isinstance(info.value, ValueError)


def test_a_section_that_is_not_a_table(tmp_path):
    path, message = error_for(tmp_path, 'env = "CartPole-v1"\n')
    assert message == f'{path}: env: expected a table [env], got "CartPole-v1"'


# --- unknown names -----------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("[optimizer]\npopsiz = 3", "optimizer.popsiz: unknown key; did you mean optimizer.popsize?"),
        ("[env]\nmax_step = 3", "env.max_step: unknown key; did you mean env.max_steps?"),
        ("[optimiser]\npopsize = 3", "optimiser: unknown section; did you mean [optimizer]?"),
        ("sed = 3", "sed: unknown key; did you mean seed?"),
        ("popsize = 3", "popsize: unknown key; did you mean optimizer.popsize?"),
        ("[env]\npopsize = 3", "env.popsize: unknown key; did you mean optimizer.popsize?"),
        ("[env]\nseed = 3", "env.seed: unknown key; did you mean seed (a top-level key, above the first [section])?"),
        ("[optimizer]\nzzz = 1", "optimizer.zzz: unknown key; valid keys in [optimizer]: kind, popsize, sigma0, step_size, top_directions, normalize_observations, x0_range"),
        ("[qqq]\nx = 1", "qqq: unknown section; valid top-level keys: name, seed; sections: [env], [tree], [optimizer]"),
    ],
)
def test_unknown_names_are_errors_with_the_closest_valid_name(tmp_path, text, expected):
    path, message = error_for(tmp_path, text)
    assert message.startswith(f"{path}: {expected}")


# --- file errors -------------------------------------------------------------------


def test_a_toml_syntax_error_names_the_file_and_the_position(tmp_path):
    path, message = error_for(tmp_path, "[env\nid = 1\n")
    assert message.startswith(f"{path}: invalid TOML: ")
    assert "line 1" in message


def test_a_duplicate_key_is_a_toml_error(tmp_path):
    path, message = error_for(tmp_path, "seed = 1\nseed = 2\n")
    assert message.startswith(f"{path}: invalid TOML: ")


def test_a_missing_file(tmp_path):
    path = tmp_path / "absent.toml"
    with pytest.raises(ConfigError) as info:
        load_config(path)
    assert str(info.value) == f"{path}: cannot read config file: No such file or directory"


def test_a_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes('name = "caf\xe9"\n'.encode("latin-1"))
    with pytest.raises(ConfigError, match=r"latin1\.toml: invalid TOML: not UTF-8"):
        load_config(path)


# --- overrides ---------------------------------------------------------------------


def cartpole(*overrides):
    return load_config(CONFIGS / "cartpole.toml", overrides)


def test_overrides_parse_toml_numbers():
    config = cartpole("optimizer.popsize=20", "optimizer.sigma0=0.5", "growth.stagnation_factor=3")
    assert config.optimizer.popsize == 20 and type(config.optimizer.popsize) is int
    assert config.optimizer.sigma0 == 0.5
    assert config.growth.stagnation_factor == 3.0 and type(config.growth.stagnation_factor) is float
    assert config.replace(optimizer=cartpole().optimizer, growth=cartpole().growth) == cartpole()


def test_overrides_parse_lists_and_strings():
    config = cartpole("optimizer.x0_range=[-2.0, 2]", 'tree.leaf="linear"', "env.id=Acrobot-v1")
    assert config.optimizer.x0_range == (-2.0, 2.0)
    assert config.tree.leaf == "linear"
    assert config.env.id == "Acrobot-v1"


def test_overrides_of_top_level_keys():
    config = cartpole("seed=3", "name=foo")
    assert (config.seed, config.name) == (3, "foo")


def test_a_string_key_takes_unquoted_text_as_is():
    assert cartpole("name=2024").name == "2024"
    assert cartpole("evaluation.address=").evaluation.address == ""
    assert cartpole("evaluation.address=ray://head:10001").evaluation.address == "ray://head:10001"


def test_target_none_override():
    assert cartpole("budget.target=none").budget.target is None
    assert cartpole("budget.target=none", "budget.target=10").budget.target == 10.0


def test_a_later_override_wins_and_whitespace_is_ignored():
    assert cartpole("seed=1", " seed = 2 ").seed == 2


def test_an_override_value_cannot_smuggle_in_another_key():
    with pytest.raises(ConfigError) as info:
        cartpole('seed=1\nname = "x"')
    assert "seed: expected an integer" in str(info.value)


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        ("optimizer.popsize=1", "optimizer.popsize: expected an integer from 2 to 100000, got 1"),
        ("optimizer.popsize=true", "optimizer.popsize: expected an integer from 2 to 100000, got true"),
        ("optimizer.popsize=big", 'optimizer.popsize: expected an integer from 2 to 100000, got "big"'),
        ("seed=-3", "seed: expected an integer from 0 to 4294967295, got -3"),
        ("optimizer.x0_range=[2.0, -2.0]",
         "optimizer.x0_range: expected two finite numbers [low, high] with low < high, got [2.0, -2.0]"),
        ('optimizer.kind="adam"', 'optimizer.kind: expected one of "cma", "ars", "rwg", got "adam"'),
        ("optimizer.popsize", "expected section.key=value"),
        ("=3", "expected section.key=value"),
        ("optimizer.popsiz=3", "optimizer.popsiz: unknown key; did you mean optimizer.popsize?"),
        ("optimiser.popsize=3", "optimiser: unknown section; did you mean [optimizer]?"),
        ("optimizer.kind.x=1", "optimizer.kind.x: unknown key; did you mean optimizer.kind?"),
        ("sed=3", "sed: unknown key; did you mean seed?"),
        ("optimizer=3", "optimizer: is a section"),
    ],
)
def test_a_bad_override_is_named_in_the_error(override, expected):
    with pytest.raises(ConfigError) as info:
        cartpole("seed=1", override)
    assert str(info.value).startswith(f"--set {override}: {expected}")
    assert info.value.source == f"--set {override}"


def test_overrides_must_be_a_sequence_of_strings():
    with pytest.raises(TypeError):
        apply_overrides(Config(), "seed=1")


def test_apply_overrides_to_a_config():
    assert apply_overrides(Config(), ["env.episodes=7"]).env.episodes == 7


# --- construction checks -------------------------------------------------------------


def test_building_or_replacing_checks_values_too():
    with pytest.raises(ConfigError, match=r"^optimizer\.popsize: expected an integer from 2 to 100000, got 1$"):
        OptimizerConfig(popsize=1)
    with pytest.raises(ConfigError, match=r"^growth\.max_nodes: expected an odd integer from 1 to 1023, got 8$"):
        GrowthConfig().replace(max_nodes=8)
    with pytest.raises(ConfigError, match=r"^seed: "):
        Config().replace(seed=-1)
    with pytest.raises(ConfigError, match=r"^budget\.generations: expected an integer >= 1, got 0$"):
        Config(budget={"generations": 0})


def test_building_normalises_numbers_and_ranges():
    optimizer = OptimizerConfig(sigma0=1, x0_range=[-2, 2])
    assert type(optimizer.sigma0) is float and optimizer.x0_range == (-2.0, 2.0)
    assert all(type(x) is float for x in optimizer.x0_range)


def test_numpy_scalars_are_accepted_as_plain_numbers():
    np = pytest.importorskip("numpy")
    optimizer = OptimizerConfig(popsize=np.int64(12), sigma0=np.float32(0.5), x0_range=np.array([-2.0, 2.0]).tolist())
    assert optimizer == OptimizerConfig(popsize=12, sigma0=0.5, x0_range=(-2.0, 2.0))
    assert type(optimizer.popsize) is int and type(optimizer.sigma0) is float
    with pytest.raises(ConfigError, match="got True"):
        OptimizerConfig(popsize=np.bool_(True))


def test_configs_are_immutable_and_hashable():
    config = Config()
    with pytest.raises(ValidationError):
        config.seed = 3  # type: ignore[misc]
    assert hash(config) == hash(Config())


def test_config_from_dict_names_its_source():
    with pytest.raises(ConfigError, match=r"^run/config\.json: budget\.generations: expected an integer >= 1, got 0$"):
        config_from_dict({"budget": {"generations": 0}}, "run/config.json")
    with pytest.raises(ConfigError, match=r"^src: expected a table of config sections, got \[1\]$"):
        config_from_dict([1], "src")  # type: ignore[arg-type]


# --- round trips ---------------------------------------------------------------------


def round_trip(config):
    return config_from_dict(tomllib.loads(dump_config(config)), "dump")


@pytest.mark.parametrize("name", ["lunar_lander", "lunar_lander_axis", "lunar_lander_axis_distilled", "bipedal_walker",
                                  "cartpole"])
def test_shipped_configs_round_trip(name):
    config = load_config(CONFIGS / f"{name}.toml")
    assert round_trip(config) == config


def test_dump_writes_floats_as_floats_and_no_target_as_none(tmp_path):
    config = Config(
        optimizer=OptimizerConfig(sigma0=1.0, x0_range=(-3.0, 2.0)),
        budget=BudgetConfig(target=None, seconds=0.0),
    )
    text = dump_config(config)
    assert "sigma0 = 1.0\n" in text
    assert [type(v) for v in tomllib.loads(text)["optimizer"]["x0_range"]] == [float, float]
    assert 'target = "none"\n' in text and "seconds = 0.0\n" in text
    loaded = load_config(write(tmp_path, text))
    assert loaded == config and loaded.budget.target is None and type(loaded.optimizer.sigma0) is float


def test_dump_escapes_awkward_strings():
    name = 'a "quoted" back\\slash\nnew line\ttab \x00 \x1f \x7f é ✓ 🌲'
    config = Config(name=name, env=EnvConfig(id="treevo/CartPole-v1"), evaluation=EvaluationConfig(address="'"))
    assert round_trip(config) == config


def test_extreme_numbers_round_trip():
    config = Config(
        seed=2**32 - 1,
        optimizer=OptimizerConfig(sigma0=5e-324, x0_range=(-1e308, 1.7976931348623157e308)),
        budget=BudgetConfig(target=-0.1, generations=2**63 - 1, seconds=1e-300),
        growth=GrowthConfig(max_nodes=1023),
    )
    assert round_trip(config) == config


def test_restarts_that_grow_the_population_past_the_bound_are_refused_before_training(tmp_path):
    # IPOP doubles popsize per restart: 15 * 2**13 = 122,880 is past the bound, 15 * 2**12 is not
    assert Config(optimizer=OptimizerConfig(restarts=12)).optimizer.restarts == 12
    path, message = error_for(tmp_path, "[optimizer]\nrestarts = 13\n")
    assert message == (f"{path}: optimizer.restarts: the last restart's population, popsize × restart_popsize ^ "
                       "restarts, expected at most 100000, got 15 × 2 ^ 13")
    error_for(tmp_path, "[optimizer]\nrestarts = 9223372036854775807\n")  # no OverflowError
    assert Config(optimizer=OptimizerConfig(restarts=2**63 - 1, restart_popsize=1.0))  # a constant population


def test_dict_round_trip_is_json_ready():
    config = Config(budget=BudgetConfig(target=None))
    data = json.loads(json.dumps(config_to_dict(config)))
    assert config_from_dict(data, "json") == config


finite = st.floats(allow_nan=False, allow_infinity=False)
positive = st.floats(min_value=0.0, exclude_min=True, allow_infinity=False)
text = st.text(min_size=1)


ranges = st.tuples(finite, finite).filter(lambda pair: pair[0] != pair[1]).map(lambda pair: tuple(sorted(pair)))


def ints(low, high=2**63 - 1):
    return st.integers(low, high)


configs = st.builds(
    Config,
    name=text,
    seed=ints(0, 2**32 - 1),
    env=st.builds(
        EnvConfig,
        id=text,
        max_steps=ints(1),
        episodes=ints(1, 100_000),
        shaping=st.sampled_from(["none", "bipedal", "clip"]),
    ),
    tree=st.builds(TreeConfig, leaf=st.sampled_from(["constant", "linear", "perceptron"]),
                   split=st.sampled_from(["linear", "axis"]),
                   box_leaves=st.sampled_from(["centred", "unit"])),
    optimizer=st.builds(
        OptimizerConfig,
        kind=st.sampled_from(["cma", "ars", "rwg"]),
        popsize=ints(2, 100_000),
        sigma0=positive,
        step_size=positive,
        top_directions=ints(0),
        normalize_observations=st.booleans(),
        x0_range=ranges,
    ),
    growth=st.builds(
        GrowthConfig,
        strategy=st.sampled_from(["random", "most-activated", "none"]),  # "failures" needs linear splits
        cma=st.sampled_from(["warm", "reset"]),
        failure_episodes=ints(2, 100_000),
        failure_window=ints(0, 100_000),
        sigma_floor=positive | st.just(0.0),
        stagnation_factor=positive | st.integers(1, 10),  # ints are converted to floats
        max_nodes=ints(0, 511).map(lambda k: 2 * k + 1),
    ),
    budget=st.builds(
        BudgetConfig,
        target=st.none() | finite | st.integers(-1000, 1000),
        generations=ints(1),
        evaluations=ints(0),
        env_steps=ints(0),
        seconds=st.floats(min_value=0.0, allow_infinity=False),
    ),
    evaluation=st.builds(
        EvaluationConfig,
        backend=st.sampled_from(["serial", "process", "ray"]),
        workers=ints(0, 1024),
        address=st.text(),
    ),
)


@settings(max_examples=300, deadline=None)
@given(configs)
def test_any_valid_config_round_trips_through_toml_and_dict(config):
    assert round_trip(config) == config
    assert config_from_dict(config_to_dict(config), "dict") == config
    assert apply_overrides(config, []) == config



# Any parsed TOML or JSON, valid or not: wrong types, unknown keys, tables where values go.
values = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(),
                      lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(), inner, max_size=2),
                      max_leaves=4)
SECTIONS = {k: v for k, v in config_to_dict(Config()).items() if isinstance(v, dict)}
KEYS = st.sampled_from([k for keys in SECTIONS.values() for k in keys] + ["name", "seed", "zzz"])
data = st.dictionaries(st.sampled_from([*SECTIONS, "name", "seed", "zzz"]),
                       st.dictionaries(KEYS, values, max_size=3) | values, max_size=4)


@settings(max_examples=300, deadline=None)
@given(data)
def test_any_bad_data_is_a_config_error_in_treevos_words(data):
    try:
        config_from_dict(data, "src")
    except ConfigError as e:
        assert str(e).startswith("src: ") and "pydantic" not in str(e) and "validation error" not in str(e)
        assert e.key is not None and str(e).startswith(f"src: {e.key}: ")


# --- the schema and the generated reference ---------------------------------------


def test_the_schema_command_prints_every_key_with_its_description(capsys):
    assert main(["config", "--schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    top = {k for k, v in config_to_dict(Config()).items() if k not in SECTIONS}
    assert {k for k, p in schema["properties"].items() if p.get("description")} == top
    for section, keys in SECTIONS.items():
        model = schema["$defs"][schema["properties"][section]["$ref"].rsplit("/", 1)[1]]
        assert model["additionalProperties"] is False
        assert {k for k, p in model["properties"].items() if p.get("description")} == set(keys)
    assert schema["$defs"]["EnvConfig"]["properties"]["shaping"]["enum"] == ["none", "bipedal", "clip"]
    assert {"const": "none"} in schema["$defs"]["BudgetConfig"]["properties"]["target"]["anyOf"]


def test_the_reference_lists_every_key_with_what_it_takes_and_its_default():
    text = reference_markdown()
    for section, keys in SECTIONS.items():
        assert f"## [{section}]" in text and all(f"| `{k}` | " in text for k in keys)
    assert "| `popsize` | an integer from 2 to 100000 | `15` | individuals evaluated per generation" in text
    assert '| `target` | a finite number, or "none" for no target | `200.0` |' in text
    assert '| `strategy` | one of "random", "most-activated", "failures", "none" | `"random"` |' in text
    assert "| `x0_range` | two finite numbers [low, high] with low < high | `[-1.0, 1.0]` |" in text


def test_docs_config_md_is_the_generated_reference():
    assert (REPO / "docs" / "config.md").read_text(encoding="utf-8") == reference_markdown(), (
        "docs/config.md is stale: regenerate it with `treevo config --reference > docs/config.md`")


def test_config_without_a_file_is_a_usage_error(capsys):
    assert main(["config"]) == 2
    assert "expected a config file" in capsys.readouterr().err
