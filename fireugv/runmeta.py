"""What is written beside every run, report and benchmark: the source commit, the run's metadata,
and the atomic writes that keep a file whole when the process is killed mid-write."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from . import __version__


def git_commit() -> str:
    """The source checkout's commit (``git describe --always --dirty``: -dirty marks local edits),
    or "unknown" outside a checkout. Runs, reports and benchmarks all record it through here."""
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty"], cwd=Path(__file__).parent,
                             capture_output=True, text=True, timeout=5)  # fmt: skip
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def run_meta(command: str, resumed_from: Path | None) -> dict:
    """A run's ``meta.json``: package version, git commit, the command that started it, the
    checkpoint it resumed from (or None) and the Python version."""
    return {"version": __version__, "commit": git_commit(), "command": command,
            "resumed_from": str(resumed_from) if resumed_from else None,
            "python": sys.version.split()[0]}  # fmt: skip


def atomic_save(obj, path: Path) -> None:
    """``torch.save(obj, path)``, atomically: a kill mid-write leaves the file as it was."""
    import torch

    tmp = path.with_name(path.name + ".tmp")
    torch.save(obj, tmp)
    os.replace(tmp, path)


def atomic_write_text(path: Path, text: str) -> None:
    """``path.write_text(text)``, atomically: a kill mid-write leaves the file as it was."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, newline="")
    os.replace(tmp, path)
