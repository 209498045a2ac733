"""The docs describe the system as it is: no development-history narrative in the repository's text
files, and every repository path the main READMEs name exists."""

from __future__ import annotations

import glob
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
THIS = Path(__file__).resolve().relative_to(ROOT).as_posix()  # holds the patterns themselves

# data and raw output, not prose: run logs, tables of numbers, weights, pictures
DATA_SUFFIXES = {".json", ".csv", ".npz", ".npy", ".pt", ".png", ".pgm", ".jpg", ".txt", ".rrd"}

# the order things were tried in is git's to keep
NARRATIVE = re.compile(
    r"(?<![a-z])sessions?[ _-]?\d+"  # "session 5", "sessions 7-8", a file named "..._session5"
    r"|(?<![a-z])stages? \d+"  # "stage 3"
    r"|since stage"
    r"|today's main\.yaml"
    r"|session log"
    r"|this session"
    r"|was the shipped policy until",
    re.IGNORECASE,
)

# the READMEs whose repository paths must exist
INDEXES = ("README.md", "results/README.md", "experiments/README.md")
REPO_PATH = re.compile(r"(?<![\w./-])((?:results|experiments|configs|maps)/[\w./*?<>{}\[\]-]*)")
PLACEHOLDER = re.compile(r"[<>{}\[\]]")


def repo_files() -> list[str]:
    """Tracked files and untracked ones git does not ignore, relative to the root."""
    try:
        out = subprocess.run(
            ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
            cwd=ROOT, capture_output=True, check=True, timeout=30,
        ).stdout  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        pytest.skip("not a git checkout")
    return sorted({p for p in out.decode().split("\0") if p})


def text_of(path: str) -> str | None:
    """The file's text, or None for data files, binary files and files gone from the tree."""
    if Path(path).suffix.lower() in DATA_SUFFIXES or path == THIS:
        return None
    try:
        raw = (ROOT / path).read_bytes()
    except OSError:  # listed by git, deleted in the work tree
        return None
    if b"\0" in raw[:8192]:
        return None
    return raw.decode("utf-8", errors="replace")


def narrative_hits(files: list[str]) -> list[str]:
    hits = []
    for path in files:
        text = text_of(path)
        if text is None:
            continue
        if NARRATIVE.search(path):
            hits.append(f"{path}: (the file's name)")
        for n, line in enumerate(text.splitlines(), 1):
            if NARRATIVE.search(line):
                hits.append(f"{path}:{n}: {line.strip()[:160]}")
    return hits


def test_no_development_narrative_in_any_text_file():
    """No numbered sessions or stages, "since stage N", "today's main.yaml", "this session", a
    session log or "was the shipped policy until" in any text file: git log keeps the history."""
    hits = narrative_hits(repo_files())
    assert not hits, "development narrative (say what is, not when):\n" + "\n".join(hits)


def test_the_narrative_pattern_catches_what_it_should():
    caught = ["in session 5 we", "Sessions 7-8:", "at stage 3", "since stage 2", "today's main.yaml",
              "## Session log", "run this session", "bc_probe_session5.md",
              "It was the shipped policy until then"]  # fmt: skip
    passed = ["start_new_session=True", "a training session's time", "failure stages",
              "per-stage profile", "the stage it failed at"]  # fmt: skip
    assert all(NARRATIVE.search(s) for s in caught)
    assert not any(NARRATIVE.search(s) for s in passed)


def named_paths(text: str) -> list[str]:
    """Repository paths a text names (``results/...``, ``experiments/...``, ``configs/...``,
    ``maps/...``), trailing punctuation stripped; placeholders (``<seed>``, ``{a,b}``) left out."""
    out = []
    for m in REPO_PATH.finditer(text):
        path = m.group(1).rstrip(".,;:!?)")
        if path.endswith("**"):  # Markdown bold round the path, not a glob
            path = path.rstrip("*")
        if not PLACEHOLDER.search(path):
            out.append(path)
    return out


def exists(path: str) -> bool:
    if any(c in path for c in "*?"):
        return bool(glob.glob(path, root_dir=ROOT))
    return (ROOT / path).exists()


@pytest.mark.parametrize("index", INDEXES)
def test_every_path_a_readme_names_exists(index):
    text = (ROOT / index).read_text()
    missing = sorted({p for p in named_paths(text) if not exists(p)})
    assert not missing, f"{index} names paths not in the repository:\n" + "\n".join(missing)


def test_named_paths_strip_punctuation_and_skip_placeholders():
    text = ("see `results/main/`, results/runs/README.md. and results/deviations/short_100k*;"
            " **maps/test**, `configs/<variant>.yaml`, results/main/<name>/ and runs/results/x")  # fmt: skip
    assert named_paths(text) == ["results/main/", "results/runs/README.md",
                                 "results/deviations/short_100k*", "maps/test"]  # fmt: skip
