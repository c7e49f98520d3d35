"""The pages a newcomer reads: README.md, docs/ and results/. Every link and results/ path they name
exists, and the README stays a front page."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "results"
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), RESULTS / "README.md",
         *sorted(RESULTS.glob("*/README.md")),
         *sorted(RESULTS.glob("*/*/README.md")), ROOT / "benchmarks" / "README.md"]


def anchor(heading: str) -> str:
    """GitHub's anchor for a markdown heading."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_path_and_link_a_page_names_exists(page):
    text = page.read_text()
    named = [m.rstrip(".,") for m in re.findall(r"(?<![\w/.])results/[\w./-]+", text)]
    assert [p for p in named if not (ROOT / p).exists()] == [], f"{page} names results/ paths that do not exist"
    for target, fragment in re.findall(r"\]\(([^)#\s]*)(?:#([^)\s]+))?\)", text):
        if target.startswith("http"):
            continue
        path = (page.parent / target).resolve() if target else page  # (#anchor): a heading of this page
        assert path.exists(), f"{page}: link to {target}, which does not exist"
        if fragment:
            headings = re.findall(r"^#+ (.+)$", path.read_text(), flags=re.M)
            assert fragment in {anchor(h) for h in headings}, f"{page}: no heading #{fragment} in {target}"


def test_the_readme_is_a_front_page():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 150
    cells = [cell.strip() for line in lines if line.startswith("|") for cell in line.strip("|").split("|")]
    assert [c for c in cells if len(c) > 120] == [], "README table cells of a few words; detail goes to docs/"
