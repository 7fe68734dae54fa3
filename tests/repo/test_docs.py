"""The project is self-contained: no file cites a document outside the repository, and every relative link in
the README and docs/ points to a file that exists."""
import re
import subprocess
from pathlib import Path

from helpers import REPO

FOLDERS = ["src", "tests", "docs", "tools", "benchmarks", "samples", ".ci"]
TEXT = {".py", ".md", ".fx", ".fxh", ".toml", ".sh", ".lark", ".txt", ".yaml", ".json", ".snap", ".glsl", ""}
CITATION = re.compile(r"GUIDE|\.\./shared|§")


def text_files():
    """The tracked text files (every file when the tree is not a git checkout), this test excepted."""
    r = subprocess.run(["git", "ls-files", "README.md", *FOLDERS], cwd=REPO, capture_output=True, text=True)
    if r.returncode == 0 and r.stdout:
        paths = [REPO / line for line in r.stdout.splitlines()]
    else:
        paths = [REPO / "README.md", *(p for f in FOLDERS for p in (REPO / f).rglob("*") if "egg-info" not in str(p))]
    for p in paths:
        if p.is_file() and not p.is_symlink() and p.suffix in TEXT and p != Path(__file__).resolve():
            yield p


def test_no_citation_of_documents_outside_the_repository():
    hits = []
    for p in text_files():
        for i, line in enumerate(p.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            if CITATION.search(line):
                hits.append(f"{p.relative_to(REPO)}:{i}: {line.strip()[:100]}")
    assert hits == []


def test_relative_links_in_readme_and_docs_resolve():
    broken = []
    for md in [REPO / "README.md", *(REPO / "docs").rglob("*.md")]:
        for target in re.findall(r"\]\(([^)\s]+)\)", md.read_text()):
            if re.match(r"[a-z]+:", target):
                continue  # an external URL: not a file of ours
            path = target.split("#")[0]
            if path and not (md.parent / path).exists():
                broken.append(f"{md.relative_to(REPO)}: {target}")
    assert broken == []


def test_design_doc_names_the_homes_the_readme_promises():
    """README's "How it is built" sends readers to docs/design.md for conventions: the sections must exist, and
    every module either names exists."""
    design = (REPO / "docs" / "design.md").read_text()
    for heading in ("## Where each concept lives", "## Matrices and `mul`", "## Clip space and depth",
                    "## VPOS, VFACE and front faces", "## NumPy calling conventions", "## The naming convention",
                    "## Oren–Nayar: the facts the tests rely on", "## Accepted language"):
        assert heading in design, heading
    readme = (REPO / "README.md").read_text()
    named = re.findall(r"`((?:cli|lint|ir|back|proc|run|front|bench)/[\w/<>]+\.py)`", design + readme)
    assert len(named) > 30
    assert [p for p in named if "<" not in p and not (REPO / "src" / "fxtool" / p).is_file()] == []
