"""Small helpers to create PyBullet bodies on a given client (no global state)."""

from __future__ import annotations

import math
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


def compound_boxes(client, boxes: Sequence[Box], height: float, rgba, chunk: int) -> list[int]:
    """Static bodies holding ``boxes`` (standing on the floor, ``height`` tall), ``chunk`` per body."""
    bodies = []
    for start in range(0, len(boxes), chunk):
        part = boxes[start : start + chunk]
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
