"""
treevo's C++ core: binary-tree policies, growth and action decoding.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ActionSpace', 'HELD_OUT_SEED_BASE', 'MAX_FUNCTION_WEIGHTS', 'MAX_INPUTS', 'MAX_NESTING', 'MAX_OUTPUTS', 'MAX_POLICY_FILE_BYTES', 'MAX_TREE_DEPTH', 'MAX_TREE_WEIGHTS', 'NativeEnv', 'Policy', 'RewardShaping', 'Tree', 'bipedal_walker_course', 'check_json_text', 'held_out_seeds', 'load_mujoco', 'mujoco_loaded', 'mujoco_required_version', 'native_env_ids', 'native_population', 'native_rollouts', 'play_steps']
class ActionSpace:
    """
    How a leaf output becomes an action: the index of the largest output for a
    discrete space, each output clipped to [0, 1] and rescaled to [low, high] for
    a box. Build one with ActionSpace.discrete(n) or ActionSpace.box(low, high).
    """
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def box(low: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], high: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> ActionSpace:
        ...
    @staticmethod
    def discrete(n: typing.SupportsInt | typing.SupportsIndex, start: typing.SupportsInt | typing.SupportsIndex = 0) -> ActionSpace:
        ...
    @staticmethod
    def from_dict(spec: dict[str, typing.Any]) -> ActionSpace:
        ...
    def __eq__(self, arg0: ActionSpace) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def decode(self, output: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
        """
        The action for one leaf output.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        ...
    @property
    def high(self) -> list[float]:
        ...
    @property
    def low(self) -> list[float]:
        ...
    @property
    def n(self) -> int:
        ...
    @property
    def start(self) -> int:
        ...
    @property
    def tree_outputs(self) -> int:
        """
        Leaf outputs this space needs.
        """
    @property
    def type(self) -> str:
        ...
class Tree:
    """
    A full binary tree policy: splits at internal nodes (linear: go left when
    W x + b >= 0; axis: when x[feature] >= threshold), leaf functions that produce
    the output.
    
    Tree(inputs, outputs, leaf="perceptron", split="linear", seed=None) is a single
    leaf whose weights are drawn uniformly in [-1, 1] from `seed` (from the
    operating system when None).
    """
    @staticmethod
    def from_dict(spec: dict[str, typing.Any]) -> Tree:
        """
        Builds a tree from to_dict() data; ValueError names the offending field.
        """
    def __copy__(self) -> Tree:
        ...
    def __deepcopy__(self, memo: dict) -> Tree:
        ...
    def __getstate__(self) -> tuple[dict[str, typing.Any], str]:
        ...
    def __init__(self, inputs: typing.SupportsInt | typing.SupportsIndex, outputs: typing.SupportsInt | typing.SupportsIndex, leaf: str = 'perceptron', split: str = 'linear', seed: typing.SupportsInt | typing.SupportsIndex | None = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @typing.overload
    def activate(self, obs: numpy.ndarray) -> numpy.typing.NDArray[numpy.float64]:
        """
        The leaf output for one observation (float32 or float64, read in place).
        """
    @typing.overload
    def activate(self, obs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        The leaf output for one observation (float32 or float64, read in place).
        """
    @typing.overload
    def activate_batch(self, obs: numpy.ndarray) -> numpy.typing.NDArray[numpy.float64]:
        """
        Leaf outputs (n, outputs) for observations (n, inputs); releases the GIL.
        """
    @typing.overload
    def activate_batch(self, obs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        Leaf outputs (n, outputs) for observations (n, inputs); releases the GIL.
        """
    def activation_counts(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        How often each node was activated, pre-order.
        """
    def add_node(self, seed: typing.SupportsInt | typing.SupportsIndex, strategy: str = 'random') -> numpy.typing.NDArray[numpy.int64]:
        """
        Grows the tree by two nodes without changing its policy and returns the growth
        map: for every index of the new weight vector, the old index its value came
        from, or -1 where it is new. `strategy` is "random" (the thesis' random walk)
        or "most-activated" (the leaf reached most often).
        """
    def add_node_at(self, leaf: typing.SupportsInt | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.int64]:
        """
        add_node at the leaf with this pre-order index; `seed` draws a new root split.
        """
    def axis_features(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        One int per flat weight (get_weights' order): the feature an axis split tests
        where the weight is that split's threshold, -1 for every other weight.
        """
    def copy(self) -> Tree:
        """
        A deep copy.
        """
    def fold_input_scaling(self, weights: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], shift: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], scale: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> numpy.typing.NDArray[numpy.float64]:
        """
        Weight vectors (one, or one per row) for this structure whose functions read
        the normalised observation (x - shift) * scale, rewritten for functions that
        read x itself: the same policy up to rounding. Returns new arrays.
        """
    def fold_leaf_outputs(self, weights: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], scale: typing.SupportsFloat | typing.SupportsIndex, offset: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        Weight vectors (one, or one per row) rewritten so that every leaf outputs
        scale * y + offset where it output y (linear and constant leaves only).
        Returns new arrays.
        """
    def get_weights(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The learnable weights as one float64 vector, pre-order over nodes.
        """
    def input_terms(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        One bool per flat weight (get_weights' order): True where it multiplies an
        input (weight_roles() == 0).
        """
    def leaf_index(self, obs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> int:
        """
        Pre-order index of the leaf the observation reaches; counts nothing.
        """
    def pick_random_leaf(self, seed: typing.SupportsInt | typing.SupportsIndex) -> int:
        """
        Pre-order index of the leaf add_node(seed) would grow at.
        """
    def reset_activation_counts(self) -> None:
        ...
    def rules(self, names: collections.abc.Sequence[str] | None = None, precision: typing.SupportsInt | typing.SupportsIndex = 3, actions: ActionSpace | None = None, action_names: collections.abc.Sequence[str] | None = None) -> str:
        """
        Nested if/else rules, one line per split or leaf; with a discrete action space `actions`, a
        constant leaf prints as the action it chooses (its name from `action_names`, else "action k").
        """
    def set_weights(self, weights: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        """
        Sets all learnable weights; a wrong length or a non-finite value raises and changes nothing.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The tree as the plain nested NODE description of the policy file.
        """
    def to_dot(self, names: collections.abc.Sequence[str] | None = None, precision: typing.SupportsInt | typing.SupportsIndex = 3, actions: ActionSpace | None = None, action_names: collections.abc.Sequence[str] | None = None) -> str:
        """
        Graphviz DOT text; `actions` and `action_names` as for rules().
        """
    def weight_roles(self) -> numpy.typing.NDArray[numpy.int8]:
        """
        One int8 per flat weight (get_weights' order): 0 where it multiplies an input
        (an entry of a linear or perceptron W), 1 for such a function's bias, 2 for a
        constant leaf's output.
        """
    @property
    def depth(self) -> int:
        """
        Edges on the longest root-to-leaf path (0 for one leaf).
        """
    @property
    def inputs(self) -> int:
        """
        Length of an observation.
        """
    @property
    def num_leaves(self) -> int:
        ...
    @property
    def num_nodes(self) -> int:
        ...
    @property
    def num_weights(self) -> int:
        """
        Length of the flat learnable weight vector.
        """
    @property
    def outputs(self) -> int:
        """
        Length of a leaf output.
        """
    @property
    def split(self) -> str:
        """
        The split kind growth creates: "linear" or "axis" (a tree read from a dict keeps its root's, else "linear").
        """
    @split.setter
    def split(self, arg1: str) -> None:
        ...
class Policy:
    """
    A tree together with the action space it acts in (the content of a policy
    file). The tree is shared, not copied: setting its weights changes the policy.
    """
    @staticmethod
    def from_dict(spec: dict[str, typing.Any]) -> Policy:
        """
        Validates and builds a policy; ValueError names the offending field.
        """
    def __init__(self, tree: Tree, action_space: ActionSpace, env_id: str | None = None) -> None:
        ...
    @typing.overload
    def act(self, obs: numpy.ndarray) -> typing.Any:
        """
        The action for one observation: an int (discrete) or a float64 array (box).
        """
    @typing.overload
    def act(self, obs: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
        """
        The action for one observation: an int (discrete) or a float64 array (box).
        """
    def actor(self) -> collections.abc.Callable:
        """
        ``act`` for an episode loop: a function obs -> action that gives the same
        actions, but writes a box action into one float64 array that it returns again
        at the next call unless something still holds it, so a step allocates nothing.
        Keeping an action (or an env keeping it) is safe: the next call then fills a
        fresh array.
        """
    def to_dict(self) -> dict[str, typing.Any]:
        """
        The whole policy file as plain data.
        """
    @property
    def action_space(self) -> ActionSpace:
        ...
    @property
    def env_id(self) -> str | None:
        ...
    @property
    def observation_dim(self) -> int:
        ...
    @property
    def tree(self) -> Tree:
        ...
class NativeEnv:
    """
    A native C++ environment with Gymnasium's reference dynamics, by id:
    NativeEnv("CartPole-v1") or NativeEnv("treevo/CartPole-v1"); native_env_ids()
    lists them. Observations are float64 arrays of the simulator state (Gymnasium
    returns the same values as float32). There is no time limit here: stop at
    max_episode_steps, as Gymnasium's TimeLimit does. For a Gymnasium env use
    gymnasium.make("treevo/<id>").
    """
    def __copy__(self) -> NativeEnv:
        ...
    def __deepcopy__(self, memo: dict) -> NativeEnv:
        ...
    def __getstate__(self) -> tuple[str, numpy.typing.NDArray[numpy.float64]]:
        ...
    def __init__(self, id: str) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def benchmark_random_steps(self, steps: typing.SupportsInt | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> float:
        """
        Seconds for `steps` steps with random actions in C++ (resets on termination and at the time limit included); for benchmarks/native_envs.py.
        """
    def clone(self) -> NativeEnv:
        """
        An independent copy.
        """
    def get_state(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The full simulator state (e.g. CartPole's (x, x_dot, theta, theta_dot)).
        """
    def reset(self, seed: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        Starts an episode from a state drawn with this seed; returns the observation.
        """
    def set_state(self, state: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Continues from this state (as from Gymnasium's env.unwrapped.state); returns the observation.
        """
    def step(self, action: typing.Any) -> tuple[numpy.typing.NDArray[numpy.float64], float, bool]:
        """
        One step: an integer action (discrete) or an array (box). Returns (obs, reward, terminated).
        """
    @property
    def action_space(self) -> ActionSpace:
        ...
    @property
    def id(self) -> str:
        """
        The Gymnasium id it mirrors, without the treevo/ namespace.
        """
    @property
    def max_episode_steps(self) -> int:
        """
        The registered time limit.
        """
    @property
    def observation_dim(self) -> int:
        ...
    @property
    def reward_threshold(self) -> float | None:
        """
        The registered solved score, or None.
        """
class RewardShaping:
    """
    A shaping env.shaping names, read once: "none" leaves a step's reward, "clip"
    clips it into [-1, 1], "bipedal" makes a fall's -100 a 0. ValueError for another
    name. Called as play_steps' shaping hook, (reward, terminated, obs) -> the shaped
    reward; play_steps applies it in C++ without the call.
    """
    def __call__(self, reward: typing.SupportsFloat | typing.SupportsIndex, terminated: typing.Any, obs: typing.Any) -> float:
        ...
    def __init__(self, name: str) -> None:
        ...
def bipedal_walker_course(seed: typing.SupportsInt | typing.SupportsIndex, env_id: str = 'BipedalWalkerHardcore-v3') -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The course NativeEnv(env_id).reset(seed) lays, for one of the walker's ids: (ground_y, the ground's height at x = i * 14 / 30, i < 200; boxes, an (n, 4) array of the obstacles' (x_left, y_bottom, x_right, y_top) in Gymnasium's units).
    """
def check_json_text(data: bytes) -> None:
    """
    The checks every policy reader makes on a file's bytes before parsing them: no
    UTF-8 byte order mark, valid UTF-8, objects and arrays nested at most
    MAX_NESTING deep. ValueError names the problem (and the top-level field).
    """
def held_out_seeds(seed: typing.SupportsInt | typing.SupportsIndex, episodes: typing.SupportsInt | typing.SupportsIndex) -> list[int]:
    """
    The seeds of a held-out evaluation (treevo eval, treevo-eval): HELD_OUT_SEED_BASE
    (2**31) + seed + i for episode i. Training seeds stay below HELD_OUT_SEED_BASE.
    ValueError for episodes < 0 or a seed whose seeds would pass 2**64 - 1.
    """
def load_mujoco(path: str) -> None:
    """
    Opens libmujoco at `path` for the MuJoCo envs (treevo.native_envs does, from the installed mujoco package). RuntimeError naming the path when it cannot be opened or is another release than mujoco_required_version().
    """
def mujoco_loaded() -> bool:
    """
    Whether libmujoco is loaded (the MuJoCo envs are available).
    """
def mujoco_required_version() -> str:
    """
    The MuJoCo release treevo is compiled against; only its libmujoco loads.
    """
def native_env_ids() -> list[str]:
    """
    The ids of the native environments (without the treevo/ namespace); the MuJoCo ones once libmujoco is loaded.
    """
def native_population(tree: Tree, env_id: str, population: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], seeds: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], max_steps: typing.SupportsInt | typing.SupportsIndex | None = None, threads: typing.SupportsInt | typing.SupportsIndex = 0, observations: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, shaping: str = 'none', raw_returns: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int64]]:
    """
    Episodes of a population of weight vectors on the native environment `env_id`,
    in C++ on a thread pool with the GIL released: treevo.runner's Episodes for a
    treevo/ environment.
    
    `tree` gives the structure (it is copied, never changed); row i of
    `population` (n, tree.num_weights) is individual i's flat weight vector. Every
    individual plays every seed in `seeds` (at least one) for at most `max_steps`
    steps (None: the env's time limit; never beyond it), acting in the env's action
    space.
    
    Returns (returns, lengths), (individuals, seeds) arrays of float64 and int64:
    row i is what native_rollouts gives with individual i's weights, bit for
    bit. `threads`:
    0 for one per hardware thread; the results never depend on it.
    `observations`, if given, a C-contiguous float64 array of (individuals, seeds,
    1 + 2 * inputs) values, gets each episode's observation sums added: count, the
    sum of each input and the sum of its squares, over the observations acted on.
    `shaping` (env.shaping's names: "none", "clip", "bipedal"; RewardShaping)
    shapes each step's reward summed into `returns`; `raw_returns`, if given, a
    C-contiguous float64 array of (individuals, seeds), gets the env's own returns.
    ValueError for
    a wrong population shape, a non-finite weight (naming its row and column), no
    seeds, an unknown shaping, or a tree that does not fit the env.
    """
@typing.overload
def native_rollouts(policy: Policy, env_id: str, seeds: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], max_steps: typing.SupportsInt | typing.SupportsIndex | None = None) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int64]]:
    """
    Episodes of `policy` on the native environment `env_id` ("treevo/CartPole-v1"
    or "CartPole-v1"), one per seed, run entirely in C++ with the GIL released.
    
    Returns (returns, lengths): float64 and int64 arrays, one entry per seed, in
    seed order. Each episode starts from env.reset(seed) and runs until the env
    terminates or `max_steps` steps (None: the env's time limit; never beyond it):
    the numbers of the step-by-step Python loop (NativeEnv.reset(seed), then
    step(policy.act(obs)) summing rewards), bit for bit. The policy acts with its
    own tree, so its activation counts grow as with Policy.act; do not change the
    tree from another thread meanwhile. ValueError when the policy does not fit
    the env (observation width, action space) or max_steps < 1.
    """
@typing.overload
def native_rollouts(tree: Tree, env_id: str, seeds: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], max_steps: typing.SupportsInt | typing.SupportsIndex | None = None, shaping: str = 'none', raw_returns: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int64]]:
    """
    native_rollouts with a bare tree, acting in the env's own action space; `shaping` and
    `raw_returns` (one value per seed) as for native_population.
    """
def play_steps(policy: Policy, step: typing.Any, obs: typing.Any, max_steps: typing.SupportsInt | typing.SupportsIndex, shaping: typing.Any = None, on_step: typing.Any = None, observations: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None) -> tuple[float, int, float]:
    """
    Steps an env from observation ``obs`` until it terminates, truncates or has
    taken ``max_steps`` steps, acting with ``policy`` (as ``Policy.actor`` does).
    ``step`` is the env's step function; ``shaping(reward, terminated, obs)``, if
    given, gives the shaped reward of each step (a RewardShaping is applied without
    a Python call), and ``on_step()`` is called after
    each step. Returns (shaped return, steps, raw return); without shaping the two
    returns are equal. ``observations``, if given (float64, 1 + 2 * inputs values),
    gets the observation sums of the episode added: count, each input's sum and
    the sum of its squares, over the observations acted on.
    """
HELD_OUT_SEED_BASE: int = 2147483648
MAX_FUNCTION_WEIGHTS: int = 16777216
MAX_INPUTS: int = 65536
MAX_NESTING: int = 264
MAX_OUTPUTS: int = 65536
MAX_POLICY_FILE_BYTES: int = 67108864
MAX_TREE_DEPTH: int = 256
MAX_TREE_WEIGHTS: int = 67108864
