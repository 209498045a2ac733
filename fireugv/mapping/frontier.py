"""The way to the nearest floor still to search, as far as the observation window shows it.

The agent's crops are an 8 m window. Beyond it, floor the camera never looked at is invisible to
it, while the A* baseline plans to the nearest such floor over the whole map. ``search_exit`` finds
where the shortest known-free path to that floor leaves the window, so the observation can mark
its bearing on the crop's border (``observation.border_search``).

The rules:

1. **Grid.** The maps are pooled onto ``cell`` blocks: *blocked* where any map cell is occupied,
   *unknown* where every map cell is, *known free* otherwise.
2. **Goals** are known-free blocks next to unknown ones (frontiers) or with no searched map cell,
   as A*'s exploration goals. Unsearched patches narrower than two blocks (specks, strips along
   walls) and everything within ``skip`` of the robot (the camera cannot look down at it) are not.
3. **Path.** A breadth-first wave from the robot's block over known-free blocks, 8-connected (a
   diagonal counts one step: a bearing, not a length), up to ``reach``. The first goal it meets is
   the nearest; walking back from it down the wave gives the path.
4. **Exit.** The last block on that path, from the robot, that is outside the window. None when
   the goal is inside the window (the crop shows it) or no goal is in reach.
"""

from __future__ import annotations

import cv2
import numpy as np

from ..geometry import Pose2
from ..grid import GridSpec, block_any, block_occupancy

FREE_U8, OCCUPIED_U8 = 90, 170  # occupancy thresholds, as the A* baseline's defaults
NEIGHBOURS = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))


def search_goals(occupancy_u8: np.ndarray, searched: np.ndarray | None, k: int,
                 robot: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(free, goal) uint8 0/1 masks over the k x k blocks (rules 1 and 2): known-free blocks, and
    those of them next to unknown ones or with floor the camera never looked at (patches narrower
    than two blocks left out). ``robot``: its block counts as free whatever the map says."""
    blocked, unknown = block_occupancy(occupancy_u8, k, FREE_U8, OCCUPIED_U8)
    blocked, unknown = blocked.view(np.uint8), unknown.view(np.uint8)  # 0/1, for the arithmetic
    free = (1 - blocked) & (1 - unknown)
    if robot is not None:
        free[robot] = 1
    looked = (block_any(searched, k) if searched is not None else np.zeros_like(free, bool)).view(np.uint8)
    fresh = cv2.morphologyEx(free & (1 - looked), cv2.MORPH_OPEN, np.ones((2, 2), np.uint8))
    goal = free & (cv2.dilate(unknown, np.ones((3, 3), np.uint8)) | fresh)
    return free, goal


def search_distance(occupancy_u8: np.ndarray, searched: np.ndarray | None, spec: GridSpec,
                    cell: float = 0.3, reach: float = 40.0) -> tuple[GridSpec, np.ndarray]:  # fmt: skip
    """The path length [blocks] from every known-free block to the nearest goal (rules 1-3, the
    wave run from the goals instead of the robot), over ``spec.coarsened(k)`` for ``cell``: 0 on a
    goal, -1 where no goal is within ``reach`` [m] (or on blocked and unknown blocks). Going
    downhill from any block leads to the nearest floor still to search."""
    k = max(1, int(round(cell / spec.resolution)))
    coarse = spec.coarsened(k)
    free, goal = search_goals(occupancy_u8, searched, k)
    dist = np.full(coarse.shape, -1, dtype=np.int32)
    dist[goal.astype(bool)] = 0
    wave, seen, kernel = goal.copy(), goal.copy(), np.ones((3, 3), np.uint8)
    for step in range(1, int(reach / coarse.resolution) + 1):
        wave = cv2.dilate(wave, kernel) & free & (1 - seen)
        if not cv2.countNonZero(wave):
            break
        dist[wave.astype(bool)] = step
        seen |= wave
    return coarse, dist


def search_exit(occupancy_u8: np.ndarray, searched: np.ndarray, spec: GridSpec, pose: Pose2,
                half: float, cell: float = 0.3, skip: float = 0.8,
                reach: float = 40.0) -> tuple[tuple[float, float], tuple[float, float]] | None:  # fmt: skip
    """(exit, goal) world points, or None (rules in the module docstring).

    ``occupancy_u8`` and ``searched`` (bool, cells the camera looked at) are on ``spec``; the
    window is the square of half-side ``half`` [m] around ``pose``, aligned with its heading.
    """
    k = max(1, int(round(cell / spec.resolution)))
    coarse = spec.coarsened(k)
    h, w = coarse.shape
    (sr, sc), inside = coarse.world_to_cell(np.array([pose.x, pose.y]))
    if not inside:
        return None
    free, goal = search_goals(occupancy_u8, searched, k, robot=(int(sr), int(sc)))
    cv2.circle(goal, (int(sc), int(sr)), int(skip / coarse.resolution), 0, -1)

    dist = np.full((h, w), -1, dtype=np.int32)
    dist[sr, sc] = 0
    wave = np.zeros((h, w), np.uint8)
    wave[sr, sc] = 1
    seen, kernel, hit = wave.copy(), np.ones((3, 3), np.uint8), None
    for step in range(1, int(reach / coarse.resolution) + 1):
        wave = cv2.dilate(wave, kernel) & free & (1 - seen)
        if not cv2.countNonZero(wave):
            return None
        dist[wave.astype(bool)] = step
        seen |= wave
        met = wave & goal
        if cv2.countNonZero(met):
            hit = tuple(np.argwhere(met)[0])
            break
    if hit is None:
        return None

    to_robot = Pose2(pose.x, pose.y, pose.yaw).inverse()

    def outside(rc) -> bool:
        fwd, left = to_robot.transform(coarse.cell_to_world(np.array(rc)))
        return abs(fwd) > half or abs(left) > half

    if not outside(hit):
        return None
    r, c = hit
    last_out = hit
    while dist[r, c] > 0:  # down the wave to the robot, one step at a time
        r, c = next(
            (r + dr, c + dc) for dr, dc in NEIGHBOURS
            if 0 <= r + dr < h and 0 <= c + dc < w and dist[r + dr, c + dc] == dist[r, c] - 1
        )  # fmt: skip
        if outside((r, c)):
            last_out = (r, c)
        else:
            break
    exit_xy = coarse.cell_to_world(np.array(last_out))
    goal_xy = coarse.cell_to_world(np.array(hit))
    return (float(exit_xy[0]), float(exit_xy[1])), (float(goal_xy[0]), float(goal_xy[1]))
