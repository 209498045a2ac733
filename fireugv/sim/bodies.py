"""Small helpers to create PyBullet bodies on a given client (no global state)."""

from __future__ import annotations

import contextlib
import math
import os
import sys
from collections.abc import Sequence

import pybullet as p

from .walls import Box


def yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def static_box(
    client, half: tuple[float, float, float], pos, yaw: float, rgba, collide=True
) -> int:
    """A static (mass 0) box body; ``half`` are half-extents [m], ``pos`` its centre."""
    col = client.createCollisionShape(p.GEOM_BOX, halfExtents=half) if collide else -1
    vis = client.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba)
    return client.createMultiBody(0.0, col, vis, basePosition=pos, baseOrientation=yaw_quat(yaw))


# PyBullet keeps at most 16 children of a createCollisionShapeArray / createVisualShapeArray: more
# are silently dropped (collision) or crash the process (visual). Measured with pybullet 3.2.7.
MAX_COMPOUND = 16


def compound_boxes(client, boxes: Sequence[Box], height: float, rgba) -> list[int]:
    """Static bodies holding ``boxes`` (standing on the floor, ``height`` tall), 16 per body."""
    bodies = []
    for start in range(0, len(boxes), MAX_COMPOUND):
        part = boxes[start : start + MAX_COMPOUND]
        halves = [(b.w / 2, b.h / 2, height / 2) for b in part]
        frames = [(b.cx, b.cy, height / 2) for b in part]
        quats = [yaw_quat(b.yaw) for b in part]
        types = [p.GEOM_BOX] * len(part)
        col = client.createCollisionShapeArray(
            shapeTypes=types, halfExtents=halves, collisionFramePositions=frames,
            collisionFrameOrientations=quats,
        )  # fmt: skip
        vis = client.createVisualShapeArray(
            shapeTypes=types, halfExtents=halves, visualFramePositions=frames,
            visualFrameOrientations=quats, rgbaColors=[rgba] * len(part),
        )  # fmt: skip
        bodies.append(client.createMultiBody(0.0, col, vis, basePosition=(0, 0, 0)))
    return bodies


@contextlib.contextmanager
def quiet_stdout():
    """Silence C-level stdout (PyBullet prints ``argv[0]=`` when a client connects)."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        yield
        return
    sys.stdout.flush()
    saved = os.dup(fd)
    with open(os.devnull, "wb") as null:
        os.dup2(null.fileno(), fd)
    try:
        yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


def new_client():
    """A new ``p.DIRECT`` PyBullet client of its own."""
    from pybullet_utils.bullet_client import BulletClient

    with quiet_stdout():
        return BulletClient(connection_mode=p.DIRECT)
