"""The malformed-policy corpus (tests/malformed/make_corpus.py) through all three readers:
`treevo show`, `treevo eval` and `treevo-eval`. Each must exit with its status for a bad
file (2 for Python's CLI, 1 for treevo-eval; never a signal) and print one line naming the
file and the field."""

from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from treevo import _core

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "malformed"))
import make_corpus  # noqa: E402

CASES = [case for case, _ in make_corpus.build()]
READERS = ("show", "eval", "treevo-eval")


def command(reader: str, path: Path, evaluator: Path | None) -> list[str] | None:
    if reader == "treevo-eval":
        return None if evaluator is None else [str(evaluator), str(path), "--stdin"]
    extra = ["--episodes", "1"] if reader == "eval" else []
    return [sys.executable, "-m", "treevo", reader, str(path), *extra]


def prefix(reader: str, path: Path) -> str:
    return f"treevo-eval: {path}: " if reader == "treevo-eval" else f"treevo {reader}: error: {path}: "


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory, treevo_eval):
    """Every (case, reader) run once, two at a time (the suite shares two cores)."""
    evaluator = treevo_eval
    written = make_corpus.write_corpus(tmp_path_factory.mktemp("malformed"))
    jobs = {(case.name, reader): (path, command(reader, path, evaluator)) for case, path in written for reader in READERS}

    def run(job):
        path, argv = job
        if argv is None:
            return path, None
        return path, subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, timeout=300)

    with ThreadPoolExecutor(max_workers=2) as pool:
        results = dict(zip(jobs, pool.map(run, jobs.values())))
    return results


def test_the_corpus_uses_the_cores_limits():
    assert make_corpus.MAX_NESTING == _core.MAX_NESTING
    assert make_corpus.MAX_FILE_BYTES == _core.MAX_POLICY_FILE_BYTES


@pytest.mark.parametrize("reader", READERS)
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_every_reader_refuses_the_case_in_one_line_naming_file_and_field(outcomes, case, reader):
    path, result = outcomes[(case.name, reader)]
    if result is None:
        pytest.skip("treevo-eval is not built (see conftest.py)")
    stderr = result.stderr.decode("utf-8")  # printable: the readers escape what they echo
    assert result.returncode == (1 if reader == "treevo-eval" else 2), f"status {result.returncode}: {stderr}"
    assert result.stdout == b""
    assert stderr.endswith("\n") and stderr.count("\n") == 1, stderr  # one line, no traceback
    assert stderr.startswith(prefix(reader, path)), stderr
    message = stderr[len(prefix(reader, path)):]
    for fragment in case.expected:
        assert fragment in message
    language = "cpp" if reader == "treevo-eval" else "python"
    for which, fragment in case.per_reader:
        if which == language:
            assert fragment in message
    assert "json.exception" not in message and "Traceback" not in stderr
    assert len(stderr) < 2000  # echoed input is excerpted


@pytest.mark.parametrize("case", [c for c in CASES if not c.per_reader], ids=lambda c: c.name)
def test_the_readers_agree_word_for_word(outcomes, case):
    messages = set()
    for reader in READERS:
        path, result = outcomes[(case.name, reader)]
        if result is None:
            continue
        stderr = result.stderr.decode()
        if case.name in ("raw_nul_in_string", "empty_file"):  # each parser words its own syntax errors
            stderr = stderr.split("not valid JSON: ")[0]
        messages.add(stderr.removeprefix(prefix(reader, path)))
    assert len(messages) == 1, messages


@pytest.mark.parametrize("reader", READERS)
def test_an_endless_file_is_refused_by_size(reader, treevo_eval):
    argv = command(reader, Path("/dev/zero"), treevo_eval)
    if argv is None:
        pytest.skip("treevo-eval is not built")
    result = subprocess.run(argv, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=300)
    assert result.returncode == (1 if reader == "treevo-eval" else 2)
    assert result.stderr == (prefix(reader, Path("/dev/zero"))
                             + f"expected a policy file of at most {64 << 20} bytes, got more\n")
