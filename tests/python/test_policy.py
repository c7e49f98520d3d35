"""Policy: decoding actions for Gymnasium spaces, saving and loading policy files."""

import json
import subprocess
import sys
import weakref

import gymnasium as gym
import numpy as np
import pytest

import treevo


def lander_policy(growths=3):
    tree = treevo.Tree(8, 4, seed=0)
    for k in range(growths):
        tree.add_node(k)
    tree.set_weights(np.random.default_rng(0).uniform(-1, 1, tree.num_weights))
    return treevo.Policy(tree, gym.spaces.Discrete(4), env_id="LunarLander-v3")


def test_discrete_act_is_argmax_of_the_leaf_output():
    policy = lander_policy()
    for obs in np.random.default_rng(1).standard_normal((100, 8)).astype(np.float32):
        action = policy.act(obs)
        assert isinstance(action, int)
        assert action == int(np.argmax(policy.tree.activate(obs)))


def test_discrete_start_offset_is_added():
    tree = treevo.Tree(2, 3, leaf="constant", seed=0)
    tree.set_weights(np.array([0.1, 0.9, 0.5]))
    assert treevo.Policy(tree, gym.spaces.Discrete(3, start=-1)).act(np.zeros(2)) == 0


def test_box_act_clips_to_unit_and_rescales_to_the_bounds():
    tree = treevo.Tree(3, 3, leaf="constant", seed=0)
    tree.set_weights(np.array([-0.5, 0.25, 1.5]))  # clipped to 0, 0.25, 1
    space = gym.spaces.Box(low=np.array([-1, 0, 2], np.float32), high=np.array([1, 4, 3], np.float32))
    action = treevo.Policy(tree, space).act(np.zeros(3, np.float32))
    np.testing.assert_allclose(action, [-1.0, 1.0, 3.0])
    assert space.contains(action.astype(np.float32))


def test_box_perceptron_actions_stay_inside_the_space():
    tree = treevo.Tree(24, 4, seed=3)
    for k in range(4):
        tree.add_node(k)
    space = gym.make("BipedalWalker-v3").action_space
    policy = treevo.Policy(tree, space)
    for obs in np.random.default_rng(2).standard_normal((50, 24)).astype(np.float32) * 5:
        assert space.contains(policy.act(obs).astype(np.float32))


def walker_policy():
    tree = treevo.Tree(24, 4, seed=3)
    for k in range(4):
        tree.add_node(k)
    return treevo.Policy(tree, gym.make("BipedalWalker-v3").action_space)


@pytest.mark.parametrize("make_policy", [lander_policy, walker_policy])
def test_actor_acts_as_act_does(make_policy):
    policy = make_policy()
    act = policy.actor()
    for obs in np.random.default_rng(4).standard_normal((50, policy.observation_dim)) * 3:
        for given in (obs, obs.astype(np.float32), obs.tolist()):
            action, expected = act(given), policy.act(given)
            assert type(action) is type(expected)
            np.testing.assert_array_equal(action, expected)


def test_actor_reuses_its_box_action_while_nothing_else_holds_it():
    policy = walker_policy()
    act = policy.actor()
    observations = np.random.default_rng(5).standard_normal((20, 24))
    returned = []
    for obs in observations:
        returned.append(weakref.ref(act(obs)))  # a weak reference does not hold it
    assert all(ref() is returned[0]() is not None for ref in returned), "one array, alive in the actor"
    kept = [act(obs) for obs in observations]  # held: each call must fill a fresh array
    assert len({id(a) for a in kept}) == len(kept)
    for obs, action in zip(observations, kept):
        np.testing.assert_array_equal(action, policy.act(obs))


def test_actor_rejects_what_is_not_an_observation():
    act = walker_policy().actor()
    with pytest.raises(ValueError, match="must be an array of numbers, got str"):
        act("abc")
    with pytest.raises(ValueError, match=r"has shape \(3,\), the tree takes \(24,\)"):
        act(np.zeros(3))


def test_policy_shares_its_tree():
    policy = lander_policy()
    obs = np.ones(8)
    before = policy.act(obs)
    assert policy.tree is policy.tree
    policy.tree.set_weights(-policy.tree.get_weights())
    assert policy.tree.get_weights()[0] == -lander_policy().tree.get_weights()[0]
    assert isinstance(before, int)


@pytest.mark.parametrize(
    ("space", "message"),
    [
        (gym.spaces.Discrete(3), r"the tree has 4 outputs, the discrete action space needs 3"),
        (gym.spaces.Box(-1, 1, (2, 2)), r"only 1-D Box"),
        (gym.spaces.Box(-np.inf, np.inf, (4,)), r"finite bounds"),
        (gym.spaces.MultiBinary(4), r"unsupported action space"),
    ],
)
def test_mismatched_or_unsupported_spaces_are_rejected(space, message):
    with pytest.raises((ValueError, TypeError), match=message):
        treevo.Policy(treevo.Tree(8, 4, seed=0), space)


def test_a_refused_policy_leaves_no_half_built_object_in_its_traceback():
    # pybind11 does not check that a C++ object was made: a half-built policy that a traceback's
    # frame keeps (debuggers, pytest and rich tracebacks show its repr) would crash the
    # interpreter. So every policy the frames hold must be whole: in a child process, so that a
    # crash fails this test and not the whole run.
    script = """
import treevo
try:
    treevo.Policy(treevo.Tree(8, 4, seed=0), treevo.ActionSpace.discrete(3))
except ValueError as e:
    tb, held = e.__traceback__, []
    while tb is not None:
        held += [v for v in tb.tb_frame.f_locals.values() if isinstance(v, treevo.Policy)]
        tb = tb.tb_next
    for policy in held:
        repr(policy), policy.to_dict(), policy.act([0.0] * 8)
    print("frames", len(held))
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert (done.returncode, done.stdout.strip()) == (0, "frames 0"), done.stderr[-2000:]


def test_save_load_round_trip(tmp_path):
    policy = lander_policy()
    path = tmp_path / "policy.json"
    policy.save(path)
    data = json.loads(path.read_text())
    assert data["format"] == "treevo-policy" and data["version"] == 1
    assert data["observation_dim"] == 8 and data["action_space"] == {"type": "discrete", "n": 4}
    assert data["env_id"] == "LunarLander-v3"
    loaded = treevo.Policy.load(path)
    assert isinstance(loaded, treevo.Policy) and loaded.env_id == "LunarLander-v3"
    assert loaded.to_dict() == policy.to_dict()
    obs = np.random.default_rng(3).standard_normal((100, 8))
    assert [loaded.act(o) for o in obs] == [policy.act(o) for o in obs]
    assert [p.name for p in tmp_path.iterdir()] == ["policy.json"]  # no temporary left behind


def test_box_policy_round_trip(tmp_path):
    tree = treevo.Tree(24, 4, leaf="constant", seed=1)
    policy = treevo.Policy(tree, gym.spaces.Box(-1, 1, (4,)))
    policy.save(tmp_path / "p.json")
    loaded = treevo.Policy.load(tmp_path / "p.json")
    assert loaded.env_id is None
    np.testing.assert_array_equal(loaded.act(np.zeros(24)), policy.act(np.zeros(24)))


def write(tmp_path, data):
    path = tmp_path / "bad.json"
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (lambda d: d.update(format="other"), r"format: expected \"treevo-policy\""),
        (lambda d: d.update(version=3), r"version: this treevo reads versions 1 to 2, got 3"),
        (lambda d: d.update(observation_dim=6), r"tree\.inputs: the tree takes 8 inputs, observation_dim says 6"),
        (lambda d: d["action_space"].update(n=3), r"tree: the leaves have 4 outputs, action_space needs 3"),
        (lambda d: d["action_space"].update(type="multi"), r"action_space\.type: expected one of"),
        (lambda d: d.update(action_space={"type": "box", "low": [0.0] * 4, "high": [1.0] * 3}),
         r"action_space\.high: expected 4 numbers, got 3"),
        (lambda d: d.update(action_space={"type": "box", "low": [2.0] * 4, "high": [1.0] * 4}),
         r"action_space\.low\[0\]: low 2.0* is above high"),
        (lambda d: d.update(env_id=3), r"env_id: expected a string or null"),
        (lambda d: d.update(extra=1), r"extra: unknown field"),
        (lambda d: d["tree"]["right"].update(weights=[]), r"tree\.right\.weights: expected 36 numbers, got 0"),
        (lambda d: d.pop("tree"), r"tree: required field is missing"),
    ],
)
def test_load_errors_name_the_file_and_the_field(tmp_path, mutate, message):
    data = lander_policy(growths=1).to_dict()
    mutate(data)
    path = write(tmp_path, data)
    with pytest.raises(ValueError, match=message) as info:
        treevo.Policy.load(path)
    assert str(info.value).startswith(f"{path}: ")


def test_load_reports_bad_json_and_missing_files(tmp_path):
    with pytest.raises(ValueError, match=r"bad\.json: not valid JSON: .* at line 2"):
        treevo.Policy.load(write(tmp_path, '{"format":\n  oops}'))
    with pytest.raises(ValueError, match=r"missing\.json: cannot read"):
        treevo.Policy.load(tmp_path / "missing.json")


def test_action_space_decode_and_dict():
    space = treevo.ActionSpace.box([-2.0, 0.0], [2.0, 1.0])
    np.testing.assert_allclose(space.decode(np.array([0.5, 2.0])), [0.0, 1.0])
    assert treevo.ActionSpace.from_dict(space.to_dict()) == space
    assert treevo.ActionSpace.discrete(4).decode([0.1, 0.7, 0.7, 0.2]) == 1  # first on ties
    with pytest.raises(ValueError, match=r"decodes \(2,\)"):
        space.decode(np.zeros(3))


# -- nesting bombs: one error, the same in every reader, and no recursion past the limit -------

NESTING = f"expected at most {treevo._core.MAX_NESTING} nested levels of objects and arrays, got more"


def test_deep_python_data_is_refused_without_a_stack_overflow():
    # 100,000 levels once killed the process (a recursive conversion building a path per level);
    # in a child so that a regression fails this test rather than the run.
    code = """
import treevo
node = 0
for _ in range(100_000):
    node = {"left": node}
for read in (treevo.Tree.from_dict, lambda d: treevo.Policy.from_dict({"format": "treevo-policy", "tree": d})):
    try:
        read(node)
    except ValueError as e:
        print(e)
"""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines() == [f"left: {NESTING}", f"tree: {NESTING}"]


def test_cyclic_data_is_refused_as_too_deep():
    cycle = []
    cycle.append(cycle)
    with pytest.raises(ValueError, match=rf"^weights: {NESTING}$"):
        treevo.Tree.from_dict({"function": "constant", "inputs": 1, "outputs": 1, "weights": cycle})


def test_json_nested_1000_deep_is_one_error_not_a_recursion_error(tmp_path):
    text = '{"format": "treevo-policy", "action_space": ' + "[" * 1000 + "]" * 1000 + "}"
    path = write(tmp_path, text)
    with pytest.raises(ValueError) as info:
        treevo.Policy.load(path)
    assert str(info.value) == f"{path}: action_space: {NESTING}"


def test_the_deepest_valid_tree_saves_and_loads(tmp_path):
    tree = treevo.Tree(2, 2, leaf="constant", seed=0)
    for _ in range(treevo._core.MAX_TREE_DEPTH):
        tree.add_node_at(tree.depth, seed=0)  # the leftmost leaf, at pre-order index `depth`
    policy = treevo.Policy(tree, gym.spaces.Discrete(2))
    assert policy.tree.depth == treevo._core.MAX_TREE_DEPTH
    policy.save(tmp_path / "deep.json")
    assert treevo.Policy.load(tmp_path / "deep.json").tree.depth == treevo._core.MAX_TREE_DEPTH
    with pytest.raises(ValueError, match=r"the tree would be 257 levels deep, at most 256 are allowed"):
        tree.add_node_at(tree.depth, seed=0)


# -- numbers and text Python's json reads in its own way ---------------------------------------

def test_integers_beyond_a_double_are_refused_by_field(tmp_path):
    data = lander_policy(growths=0).to_dict()
    text = json.dumps(data).replace('"activations": 0', '"activations": ' + "9" * 5000, 1)
    with pytest.raises(ValueError, match=r"bad\.json: tree\.activations: expected an integer, got a number \(inf\)$"):
        treevo.Policy.load(write(tmp_path, text))
    data["tree"]["activations"] = 10**400  # from_dict: PyLong_AsDouble overflows; an infinity, not a SystemError
    with pytest.raises(ValueError, match=r"^tree\.activations: expected an integer, got a number \(inf\)$"):
        treevo.Policy.from_dict(data)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"\xef\xbb\xbf{}", "expected JSON text without a byte order mark, got a UTF-8 BOM (EF BB BF) at the start"),
        (b'{"env_id": "caf\xe9"}', "expected UTF-8 text, got byte 0xe9 at line 1, column 16"),
    ],
)
def test_text_that_is_not_plain_utf8_json_names_the_file(tmp_path, content, message):
    path = tmp_path / "bad.json"
    path.write_bytes(content)
    with pytest.raises(ValueError) as info:
        treevo.Policy.load(path)
    assert str(info.value) == f"{path}: {message}"


def test_files_beyond_the_size_limit_are_refused_unread(tmp_path):
    path = tmp_path / "huge.json"
    with open(path, "wb") as f:
        f.truncate(treevo._core.MAX_POLICY_FILE_BYTES + 1)  # sparse: refused by its size
    with pytest.raises(ValueError) as info:
        treevo.Policy.load(path)
    assert str(info.value) == f"{path}: expected a policy file of at most 67108864 bytes, got 67108865"
    with pytest.raises(ValueError, match=r"^/dev/zero: expected a policy file of at most 67108864 bytes, got more$"):
        treevo.Policy.load("/dev/zero")


def test_oversized_shapes_in_a_file_are_refused_before_allocating(tmp_path):
    data = {"format": "treevo-policy", "version": 1, "observation_dim": 65535,
            "action_space": {"type": "discrete", "n": 65536}, "env_id": None,
            "tree": {"function": "linear", "inputs": 65535, "outputs": 65536, "weights": []}}
    code = ("import sys, numpy as np, treevo\n"
            "try:\n    treevo.Policy.load(sys.argv[1]).act(np.zeros(65535))\n"
            "except ValueError as e:\n    print(e)\n")
    path = write(tmp_path, data)
    result = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr  # no SIGSEGV
    assert result.stdout.strip() == (f"{path}: tree.weights: expected at most 16777216 weights in a node, "
                                     "got 4294967296 (a linear node with 65535 inputs and 65536 outputs)")
