"""The topology of a map's free space: loops, junctions and dead ends of the robot's passages.

``topology(spec)`` summarises the space the robot can reach from its spawn zones (doors open, so
``MapSpec.free``) as three counts, which tell the generator's kinds apart whatever their size:

- ``loops``: independent cycles (the first Betti number): holes in the reachable free space, each a
  wall block, room block or rack block the robot can drive right round. Holes smaller than
  ``min_hole`` across (pillars, machines, crates: obstacles one sidesteps) are filled first.
- ``junctions`` and ``dead_ends``: branch points (three or more passages meet) and end points of the
  free space's skeleton, after short spurs (the corners of rooms, wiggles of the raster) are pruned.

The skeleton is Zhang and Suen's thinning ("A fast parallel algorithm for thinning digital
patterns", CACM 27(3), 1984) on a coarse copy of the floor the robot's body can cover. ``loops`` is
exact; the skeleton counts describe the layout and are stable for the generated kinds.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .mapfile import MapSpec


@dataclass(frozen=True)
class Topology:
    loops: int  # independent cycles of the reachable free space
    junctions: int  # skeleton branch points (>= 3 passages)
    dead_ends: int  # skeleton end points

    def signature(self) -> tuple[int, int, int]:
        return (self.loops, self.junctions, self.dead_ends)


def topology(spec: MapSpec, min_hole: float = 2.0, cell: float = 0.2) -> Topology:
    """Loops, junctions and dead ends of ``spec``'s free space reachable from its spawn zones.

    Parameters
    ----------
    spec : a loaded map.
    min_hole : [m] holes whose bounding box is smaller than this on both sides are filled.
    cell : [m] cell of the coarse grid the skeleton is computed on.
    """
    n, labels = cv2.connectedComponents(spec.free.astype(np.uint8), connectivity=8)
    reach = np.isin(labels, np.unique(labels[spec.spawn_mask & spec.free]))
    reach = _fill_small_holes(reach, min_hole / spec.grid.resolution)
    loops = len(_holes(reach))
    # the floor the robot's body covers (free space grown by its radius), on a coarse grid
    k = int(round(spec.robot_radius / spec.grid.resolution))
    disk = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * k + 1, 2 * k + 1))
    floor = cv2.dilate(reach.astype(np.uint8), disk)
    f = max(1, int(round(cell / spec.grid.resolution)))
    h, w = floor.shape[0] // f * f, floor.shape[1] // f * f
    # a coarse cell is floor only if all of it is: a 0.15 m wall leaves a 0.2 m gap in the floor
    coarse = floor[:h, :w].reshape(h // f, f, w // f, f).min(axis=(1, 3)) > 0
    coarse = np.pad(coarse, 1)
    skel = _thin(coarse)
    size = f * spec.grid.resolution  # [m] of a coarse cell
    depth = cv2.distanceTransform(coarse.astype(np.uint8), cv2.DIST_L2, 5) * size
    skel = _prune(skel, depth, size)
    junctions, ends = _nodes(skel)
    return Topology(loops, junctions, ends)


def _holes(free: np.ndarray) -> list[np.ndarray]:
    """Masks of the components of ``~free`` (4-connected, dual of 8-connected free) off the rim."""
    n, labels, stats, _ = cv2.connectedComponentsWithStats((~free).astype(np.uint8), connectivity=4)
    rim = set(np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])))
    return [labels == i for i in range(1, n) if i not in rim]


def _fill_small_holes(free: np.ndarray, min_cells: float) -> np.ndarray:
    n, labels, stats, _ = cv2.connectedComponentsWithStats((~free).astype(np.uint8), connectivity=4)
    rim = set(np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])))
    out = free.copy()
    for i in range(1, n):
        w, h = stats[i, cv2.CC_STAT_WIDTH], stats[i, cv2.CC_STAT_HEIGHT]
        if i not in rim and max(w, h) < min_cells:
            out |= labels == i
    return out


def _neighbours(img: np.ndarray) -> list[np.ndarray]:
    """P2..P9 of Zhang-Suen (N, NE, E, SE, S, SW, W, NW) of every pixel, N being the row before."""
    p = np.pad(img, 1)
    c = slice(1, -1)
    n, s, w, e = slice(None, -2), slice(2, None), slice(None, -2), slice(2, None)
    return [p[n, c], p[n, e], p[c, e], p[s, e], p[s, c], p[s, w], p[c, w], p[n, w]]


def _crossings(nb: list[np.ndarray]) -> np.ndarray:
    """Number of 0 -> 1 transitions round the eight neighbours."""
    return sum(((nb[i] == 0) & (nb[(i + 1) % 8] == 1)).astype(np.int32) for i in range(8))


def _thin(img: np.ndarray) -> np.ndarray:
    """Zhang-Suen thinning of a bool image to a one-pixel-wide 8-connected skeleton."""
    img = img.astype(np.uint8).copy()
    while True:
        changed = False
        for step in (0, 1):
            nb = _neighbours(img)
            p2, p3, p4, p5, p6, p7, p8, p9 = nb
            b = sum(x.astype(np.int32) for x in nb)
            m = (img == 1) & (b >= 2) & (b <= 6) & (_crossings(nb) == 1)
            if step == 0:
                m &= (p2 * p4 * p6 == 0) & (p4 * p6 * p8 == 0)
            else:
                m &= (p2 * p4 * p8 == 0) & (p2 * p6 * p8 == 0)
            if m.any():
                img[m] = 0
                changed = True
        if not changed:
            return img.astype(bool)


def _nodes(skel: np.ndarray) -> tuple[int, int]:
    """(junctions, end points) of a skeleton; adjacent branch pixels count as one junction."""
    nb = _neighbours(skel.astype(np.uint8))
    count = sum(x.astype(np.int32) for x in nb)
    ends = skel & (count == 1)
    branch = skel & (_crossings(nb) >= 3)
    n_junctions, _ = cv2.connectedComponents(branch.astype(np.uint8), connectivity=8)
    return n_junctions - 1, int(ends.sum())


def _grow(mask: np.ndarray) -> np.ndarray:
    """``mask`` and its 8 neighbours."""
    return cv2.dilate(mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)


def _prune(skel: np.ndarray, depth: np.ndarray, cell: float, max_rounds: int = 12) -> np.ndarray:
    """Remove spurs: end branches that stick out less than ``max(1 m, 0.6 r)`` past their junction.

    A branch sticks out ``length + depth(end) - depth(junction)`` beyond the largest free circle at
    its junction (radius ``r = depth(junction)``). A rectangle's medial axis has a spur to each
    corner that sticks out only about ``0.4 r``; a room or corridor off a junction sticks out by its
    length. Rounds repeat, so a room's own spurs go first and the branch into it stays.
    """
    skel = skel.copy()
    for _ in range(max_rounds):
        nb = _neighbours(skel.astype(np.uint8))
        branch = skel & (_crossings(nb) >= 3)
        if not branch.any():
            break
        near_branch = _grow(branch)
        ends = skel & (sum(x.astype(np.int32) for x in nb) == 1)
        n, labels = cv2.connectedComponents((skel & ~near_branch).astype(np.uint8), connectivity=8)
        spurs = np.zeros_like(skel)
        for i in range(1, n):
            arm = labels == i
            tip = arm & ends
            if not tip.any():
                continue  # runs between two junctions
            at = _grow(arm) & near_branch
            if not at.any():
                continue  # a free-standing path: nothing to prune back to
            r = depth[at].max()
            sticks_out = arm.sum() * cell + depth[tip].max() - r
            if sticks_out < max(1.0, 0.6 * r):
                spurs |= arm
        if not spurs.any():
            break
        skel = _thin(skel & ~spurs)  # re-thin the stubs where arms were cut
    return skel
