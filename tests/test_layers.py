"""The house stands: each module imports only from the layers below it (read with ``ast``)."""

from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "fireugv"

# layer -> fireugv sub-packages / modules it may import
ALLOWED = {
    "base": {"config", "errors", "geometry", "grid", "types", "geodesic"},
    "sim": {"config", "errors", "geometry", "grid", "types", "geodesic", "sim"},  # near-fire spawns
    "mapping": {"config", "errors", "geometry", "grid", "types", "mapping"},
    "perception": {"config", "errors", "geometry", "grid", "types", "perception"},
    "agent": {"config", "errors", "geometry", "grid", "types", "agent"},
}
HEAVY = {
    "pybullet": {"sim"},
    "pybullet_utils": {"sim"},
    "kiss_icp": {"mapping"},
    "rerun": {"record"},
}


def layer_of(path: Path) -> str:
    rel = path.relative_to(PKG)
    if len(rel.parts) > 1:
        return rel.parts[0]
    stem = rel.stem
    return "base" if stem in ALLOWED["base"] else stem


def fireugv_imports(path: Path) -> tuple[set[str], set[str]]:
    """(fireugv modules imported, third-party top-level modules imported)."""
    tree = ast.parse(path.read_text())
    ours, theirs = set(), set()
    pkg_parts = path.relative_to(PKG).parts[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(pkg_parts[: len(pkg_parts) - node.level + 1])
                mod = base + (node.module.split(".") if node.module else [])
                if not mod:
                    mod = [alias.name for alias in node.names]
                ours.add(mod[0])
            elif node.module and node.module.split(".")[0] == "fireugv":
                parts = node.module.split(".")
                ours.add(parts[1] if len(parts) > 1 else "fireugv")
            elif node.module:
                theirs.add(node.module.split(".")[0])
        elif isinstance(node, ast.Import):
            for alias in node.names:
                theirs.add(alias.name.split(".")[0])
    return ours, theirs


def test_layers_import_only_downwards():
    bad = []
    for path in PKG.rglob("*.py"):
        layer = layer_of(path)
        ours, theirs = fireugv_imports(path)
        if layer in ALLOWED:
            for mod in ours - ALLOWED[layer]:
                bad.append(f"{path.relative_to(PKG)} ({layer}) imports fireugv.{mod}")
        for mod, owners in HEAVY.items():
            if mod in theirs and layer not in owners and path.stem not in owners:
                bad.append(f"{path.relative_to(PKG)} imports {mod} (belongs in {owners})")
    assert not bad, "\n".join(bad)


def test_agent_never_sees_the_simulator():
    for path in (PKG / "agent").rglob("*.py"):
        ours, theirs = fireugv_imports(path)
        assert "sim" not in ours and "pybullet" not in theirs, path


def test_import_fireugv_is_light():
    import subprocess
    import sys

    code = "import sys, fireugv; print(','.join(m for m in ('pybullet', 'torch', 'cv2', 'matplotlib') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
