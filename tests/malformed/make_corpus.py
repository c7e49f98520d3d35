"""A corpus of malformed policy files, generated rather than committed.

Each case is a valid policy (tests/golden/cartpole_grown.policy.json) broken
in one way that once crashed a reader or leaked a message without the file or
the field: sizes whose weight count wraps, nesting bombs, numbers beyond a
double, a byte order mark, bytes that are not UTF-8, huge strings and files.
``tests/python/test_malformed.py`` feeds every case to all three readers
(``treevo show``, ``treevo eval``, ``treevo-eval``).

    python tests/malformed/make_corpus.py OUT_DIR    # write the files, list them
"""

from __future__ import annotations

import copy
import json
import sys
from dataclasses import dataclass
from pathlib import Path

BASE = Path(__file__).resolve().parents[1] / "golden" / "cartpole_grown.policy.json"
MAX_NESTING = 264  # treevo._core.MAX_NESTING; the test checks they agree
MAX_FILE_BYTES = 64 << 20  # treevo._core.MAX_POLICY_FILE_BYTES
NESTING = f"expected at most {MAX_NESTING} nested levels of objects and arrays, got more"


@dataclass(frozen=True)
class Case:
    name: str
    # Every reader's one-line message contains each of these after "FILE: ".
    expected: tuple[str, ...]
    # A subset of readers that word the problem differently (python / cpp) -> more fragments.
    per_reader: tuple[tuple[str, str], ...] = ()


def _base() -> dict:
    return json.loads(BASE.read_text())


def _with(path: list, value) -> bytes:
    spec = _base()
    node = spec
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return json.dumps(spec).encode()


def _nested_tree(depth: int) -> bytes:
    """{"format": ..., "tree": {"left": {"left": ... }}}: only nesting, built without recursion."""
    head = b'{"format": "treevo-policy", "version": 1, "tree": '
    return head + b'{"left": ' * depth + b"0" + b"}" * depth + b"}"


def _chain(depth: int) -> dict:
    """A valid tree `depth` splits deep (each split's right child a leaf)."""
    leaf = {"function": "constant", "inputs": 4, "outputs": 2, "weights": [0.0, 1.0]}
    node = copy.deepcopy(leaf)
    for _ in range(depth):
        node = {"function": "linear", "inputs": 4, "outputs": 1, "weights": [1.0, 0.0, 0.0, 0.0, 0.0],
                "left": node, "right": copy.deepcopy(leaf)}
    return node


def _axis_root(version: int = 2, **fields) -> bytes:
    """The base policy with its root split made axis-aligned (a version 2 file), `fields` over it."""
    spec = _base()
    spec["version"] = version
    spec["tree"].update({"function": "axis", "feature": 2, "weights": [0.5], **fields})
    spec["tree"] = {k: v for k, v in spec["tree"].items() if v is not None}
    return json.dumps(spec).encode()


def _replace_first(needle: bytes, replacement: bytes) -> bytes:
    text = json.dumps(_base()).encode()
    assert needle in text, needle
    return text.replace(needle, replacement, 1)


def _replace_number(key: bytes, number: bytes) -> bytes:
    """The first `key` number in the base file replaced by `number` (which json.dumps cannot write)."""
    text = json.dumps(_base()).encode()
    start = text.index(key) + len(key)
    end = start
    while text[end:end + 1].isdigit() or text[end:end + 1] in (b"-", b".", b"e", b"E", b"+"):
        end += 1
    return text[:start] + number + text[end:]


def build() -> list[tuple[Case, bytes | int]]:
    """(case, content); an int content is the size of a sparse file of zeros."""
    digits = "1" * 5000
    return [
        # 65535 x 65536: 2^32 weights, 0 in 32-bit int, so "weights": [] once validated.
        (Case("weight_count_wraps", ("tree.weights: expected at most 16777216 weights in a node, got 4294967296",)),
         _with(["tree"], {"function": "linear", "inputs": 65535, "outputs": 65536, "weights": []})),
        # 2048 x 2^20: negative in 32 bits, std::bad_alloc with no file or field.
        (Case("outputs_over_limit", ("tree.outputs: expected an integer in [1, 65536], got 1048576",)),
         _with(["tree"], {"function": "perceptron", "inputs": 2048, "outputs": 1 << 20, "weights": []})),
        (Case("nested_inputs_over_limit", ("tree.left.inputs: expected an integer in [1, 65536], got 70000",)),
         _with(["tree", "left", "inputs"], 70000)),
        (Case("observation_dim_over_limit", ("observation_dim: expected an integer in [1, 65536], got 70000",)),
         _with(["observation_dim"], 70000)),
        (Case("discrete_n_over_limit", ("action_space.n: expected an integer in [1, 65536], got 1048576",)),
         _with(["action_space", "n"], 1 << 20)),
        # Nesting bombs: a tree 100,000 deep, JSON 1,000 deep elsewhere, a bare array bomb.
        (Case("tree_nested_100000_deep", (f"tree: {NESTING}",)), _nested_tree(100_000)),
        (Case("action_space_nested_1000_deep", (f"action_space: {NESTING}",)),
         _replace_first(b'"action_space": {', b'"action_space": {"x": ' + b"[" * 1000 + b"]" * 1000 + b", ")),
        (Case("array_bomb", (f"[0]: {NESTING}",)), b"[" * 50_000 + b"]" * 50_000),
        # Within the nesting limit but one level deeper than a tree may be.
        (Case("tree_257_levels", ("tree.left.left.left", ": the tree is deeper than 256 levels")),
         _with(["tree"], _chain(257))),
        # Numbers beyond a double: Python reads inf, nlohmann refuses to parse.
        (Case("weight_1e400", ("tree.weights[0]: expected a finite number, got ",),
              (("python", "a number (inf)"), ("cpp", "1e400"))),
         _replace_number(b'"weights": [', b"1e400")),
        (Case("activations_5000_digits", ("tree.activations: expected ",),
              (("cpp", "got " + "1" * 40 + "... (5000 bytes)"), ("python", "got a number (inf)"))),
         _replace_number(b'"activations": ', digits.encode())),
        (Case("inputs_minus_5000_digits", ("tree.inputs: expected ",),
              (("cpp", "got -" + "1" * 39 + "... (5001 bytes)"), ("python", "got a number (-inf)"))),
         _replace_number(b'"inputs": ', b"-" + digits.encode())),
        # Text that is not plain UTF-8 JSON.
        (Case("utf8_bom", ("expected JSON text without a byte order mark, got a UTF-8 BOM (EF BB BF) at the start",)),
         b"\xef\xbb\xbf" + json.dumps(_base()).encode()),
        (Case("latin1_byte", ("expected UTF-8 text, got byte 0xe9 at line 1, column ",)),
         _replace_first(b'"treevo/CartPole-v1"', b'"treevo/CartP\xe9le-v1"')),
        (Case("overlong_utf8", ("expected UTF-8 text, got byte 0xc0 at line 1, column ",)),
         _replace_first(b'"treevo/CartPole-v1"', b'"treevo\xc0\xafCartPole-v1"')),
        (Case("raw_nul_in_string", ("not valid JSON: ",)), _replace_first(b'"treevo/CartPole-v1"', b'"treevo\x00"')),
        # Strings echoed as a short printable excerpt.
        (Case("format_10000_chars_with_escapes",
              ('format: expected "treevo-policy", got "\\x1b[2J\\x01' + "x" * 35 + '... (10005 bytes)"',)),
         _with(["format"], "\x1b[2J\x01" + "x" * 10000)),
        (Case("unknown_field_long_name", ("tree.right." + "k" * 40 + "... (100000 bytes): unknown field",)),
         _with(["tree", "right", "k" * 100_000], 1)),
        # Ordinary field errors, for the same one-line shape.
        (Case("short_weights", ("tree.right.weights: expected ",)), _with(["tree", "right", "weights"], [0.5])),
        (Case("weight_a_string", ("tree.weights[1]: expected a number, got a string",)),
         _with(["tree", "weights", 1], "0.5")),
        (Case("empty_file", ("not valid JSON: ",)), b""),
        # Axis splits (version 2): the feature, the shape, the version, the place.
        (Case("axis_feature_out_of_range", ("tree.feature: expected an integer in [0, 3], got 4",)),
         _axis_root(feature=4)),
        (Case("axis_without_feature", ("tree.feature: required field is missing",)), _axis_root(feature=None)),
        (Case("axis_with_two_outputs", ("tree.outputs: expected 1 (an axis split has one threshold), got 2",)),
         _axis_root(outputs=2)),
        (Case("axis_in_a_version_1_file", ("version: axis splits need version 2, got 1",)), _axis_root(version=1)),
        (Case("axis_as_a_leaf", ("tree.right.function: an axis function only splits",)),
         _with(["tree", "right"], {"function": "axis", "inputs": 4, "outputs": 1, "feature": 0, "weights": [0.0]})),
        # A key twice: Python's parser keeps the last value, nlohmann the first, so each reader
        # would act on another policy (the second weights negated; another tree; a bogus format first).
        (Case("weights_twice", ('tree: expected each key once in an object, got "weights" twice',)),
         _replace_first(b'"weights": [', b'"weights": [' + ", ".join(
             str(-w) for w in _base()["tree"]["weights"]).encode() + b'], "weights": [')),
        (Case("tree_twice", ('expected each key once in an object, got "tree" twice',)),
         _replace_first(b'"tree": {', b'"tree": {"function": "constant", "inputs": 4, "outputs": 2, '
                        b'"weights": [1, 0]}, "tree": {')),
        (Case("format_twice_escaped", ('expected each key once in an object, got "form\\u0061t" twice',)),
         _replace_first(b'{"format": ', b'{"format": "bogus", "form\\u0061t": ')),
        # Sizes: a (sparse) file just over the limit is refused by its size, unread.
        (Case("file_over_64_MiB", (f"expected a policy file of at most {MAX_FILE_BYTES} bytes, got {MAX_FILE_BYTES + 1}",)),
         MAX_FILE_BYTES + 1),
    ]


def write_corpus(out: Path) -> list[tuple[Case, Path]]:
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for case, content in build():
        path = out / f"{case.name}.json"
        with open(path, "wb") as f:
            if isinstance(content, int):
                f.truncate(content)
            else:
                f.write(content)
        written.append((case, path))
    return written


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    for case, path in write_corpus(Path(sys.argv[1])):
        print(f"{path}  {case.expected[0]}")
