"""results/ is an index and one folder per task and method: the index names what is there, and what is there loads
(that every path and link a page names exists is test_docs.py's).

No episodes are played: these checks read files only.
"""

import re
from pathlib import Path

import pytest

from treevo import Policy
from treevo.config import load_config

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "results"
INDEX = RESULTS / "README.md"
SCRIPT_SUFFIXES = {".py", ".sh", ".ipynb"}


def method_folders() -> list[Path]:
    return sorted(p for task in RESULTS.iterdir() if task.is_dir() for p in task.iterdir() if p.is_dir())


def index_links() -> list[str]:
    return re.findall(r"\]\(([^)#]+)\)", INDEX.read_text())


def is_policy(path: Path) -> bool:
    # A comparison writes NAME.md and NAME.json side by side; every other .json in results/ is a policy.
    return path.suffix == ".json" and not path.with_suffix(".md").exists()


def test_every_method_folder_is_in_the_index_with_a_readme():
    linked = {(RESULTS / link).resolve() for link in index_links()}
    folders = method_folders()
    assert len(folders) >= 10
    assert [str(f.relative_to(RESULTS)) for f in folders if f.resolve() not in linked] == []
    assert [str(f.relative_to(RESULTS)) for f in folders if not (f / "README.md").is_file()] == []


def test_results_is_at_most_two_levels_deep_and_holds_no_script():
    files = [p for p in RESULTS.rglob("*") if p.is_file()]
    too_deep = [str(p.relative_to(RESULTS)) for p in files if len(p.relative_to(RESULTS).parts) > 3]
    assert too_deep == [], "results/<task>/<method>/FILE at most"
    assert [str(p) for p in files if p.suffix in SCRIPT_SUFFIXES] == [], "scripts belong in benchmarks/, with a test"


@pytest.mark.parametrize("path", sorted(RESULTS.rglob("*.toml")), ids=lambda p: str(p.relative_to(RESULTS)))
def test_every_recorded_config_loads_and_its_init_exists(path):
    config = load_config(path)
    # tree.init is a path from the repository root, where the folders' commands are run
    assert not config.tree.init or (ROOT / config.tree.init).is_file(), f"{path}: tree.init {config.tree.init!r}"


@pytest.mark.parametrize("path", sorted(p for p in RESULTS.rglob("*.json") if is_policy(p)),
                         ids=lambda p: str(p.relative_to(RESULTS)))
def test_every_committed_policy_reads(path):
    policy = Policy.load(path)
    assert policy.env_id


def test_every_policy_folder_holds_a_policy_json():
    # A folder is either a policy's (policy.json) or a comparison's (NAME.md tables).
    for folder in method_folders():
        tables = [p for p in folder.glob("*.md") if p.name != "README.md"]
        assert (folder / "policy.json").is_file() or tables, f"{folder}: neither policy.json nor comparison tables"


def test_a_suite_folder_holds_its_readme_and_a_table_pair_per_task():
    # results/structure/ (benchmarks/structure.py) sits where a task would: TASK.md and TASK.json per task.
    suites = [p for p in RESULTS.iterdir() if p.is_dir() and not any(q.is_dir() for q in p.iterdir())]
    assert suites, "results/structure/ at least"
    for suite in suites:
        names = sorted(p.name for p in suite.iterdir())
        assert "README.md" in names, f"{suite}: no README.md"
        tables = {p.stem for p in suite.glob("*.json")}
        assert tables and names == sorted(["README.md", *(f"{t}.{x}" for t in tables for x in ("json", "md"))]), names
        assert f"]({suite.name}/)" in INDEX.read_text(), f"{suite}: not listed in results/README.md"
