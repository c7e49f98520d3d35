"""treevo: readable binary-tree policies for RL control, learned by evolution."""

from importlib.metadata import PackageNotFoundError, version

from ._core import ActionSpace, Tree
from .evaluation import evaluate
from .policy import Policy
from .seeds import held_out as held_out_seeds
from . import native_envs as _native_envs  # noqa: F401  registers the treevo/ Gymnasium ids

try:
    __version__ = version("treevo")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0"

__all__ = ["ActionSpace", "Policy", "Tree", "__version__", "evaluate", "held_out_seeds"]
