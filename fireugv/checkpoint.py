"""A training run's checkpoints: what ``last.pt``, ``policy.pt`` and ``best.pt`` hold, how they are
written and read back, and which config fields a resumed run may change.

``last.pt`` is a policy file (``fireugv.agent.policy``: format, net weights, resolved config, step,
version, commit) plus the training state: the learner (online and target nets, optimizer, update
count), the episode counters, the last episodes' statistics, the loop's RNG state and the name of
the replay file beside it (``replay_<step>.npz``, or None with ``train.save_replay`` off). Every
file is written atomically, the replay before the checkpoint that names it.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

from . import __version__
from .config import RunConfig, to_dict
from .errors import FireUGVError
from .runmeta import atomic_save, git_commit

NO_SCORE = (-1.0, -1.0, -math.inf)  # (extinguishing, navigation, return) before any evaluation
# fields that may differ between a checkpoint's config and the one a run resumes with
TRAINING_STATE = ("learner", "episodes", "restarts", "recent", "rng")
"""what a training checkpoint (``checkpoints/last.pt``) holds beside a policy file's weights and config"""


def missing_training_state(ck: dict) -> list[str]:
    """The ``TRAINING_STATE`` keys a loaded checkpoint lacks (all of them for a ``best.pt``)."""
    return [k for k in TRAINING_STATE if k not in ck]


RESUMABLE = {"train.steps", "train.log_every", "train.eval_every", "train.eval_episodes",
             "train.checkpoint_every", "train.collectors", "train.overlap", "train.executor",
             "train.actors", "train.ray_address", "learner.bf16", "learner.channels_last",
             "learner.compile", "learner.threads", "learner.device"}  # fmt: skip


def config_diff(a: dict, b: dict, prefix: str = "") -> list[str]:
    """Dotted names of the fields where two config dicts differ."""
    out = []
    for k in sorted(set(a) | set(b)):
        name = f"{prefix}{k}"
        va, vb = a.get(k), b.get(k)
        if isinstance(va, dict) and isinstance(vb, dict):
            out += config_diff(va, vb, name + ".")
        elif va != vb:
            out.append(name)
    return out


def resumed_config(cfg: RunConfig, last: Path) -> RunConfig:
    """The config a run resumed from ``last`` goes on with: the checkpoint's own, with the
    ``RESUMABLE`` fields (a longer budget, other speed options) from ``cfg``. Any other difference
    raises ``FireUGVError`` naming the fields."""
    from .agent.policy import load_checkpoint

    saved = load_checkpoint(last)["run_config"]
    diff = [k for k in config_diff(to_dict(saved), to_dict(cfg)) if k not in RESUMABLE]
    if cfg.replay.beta_steps == 0:  # "the run's budget": the saved run resolved it already
        diff = [k for k in diff if k != "replay.beta_steps"]
    if diff:
        raise FireUGVError(
            f"{last}: was trained with another config; it differs in {', '.join(diff)}. "
            "Resume with the run's own config.yaml or start a new --out"
        )
    train = {
        k.split(".")[1]: getattr(cfg.train, k.split(".")[1])
        for k in RESUMABLE
        if k.startswith("train.")
    }
    return dataclasses.replace(
        saved, learner=cfg.learner, train=dataclasses.replace(saved.train, **train)
    )


def policy_dict(net_state: dict, cfg: RunConfig, step: int) -> dict:
    """A policy file's contents (``fireugv evaluate --policy``): the online net's ``net_state``
    trained under ``cfg`` for ``step`` env steps."""
    from .agent.policy import FORMAT

    return {"format": FORMAT, "net": net_state, "config": to_dict(cfg), "step": step,
            "version": __version__, "commit": git_commit()}  # fmt: skip


def write_checkpoint(ckpt_dir: Path, policy: dict, state: dict, replay, save_replay: bool) -> Path:
    """Write ``ckpt_dir/last.pt``: ``policy`` (``policy_dict``) and the training ``state``, the
    replay first (``replay_<step>.npz``, when ``save_replay``), then ``last.pt`` naming it (each
    atomic), then the older replay files go. Returns the path of ``last.pt``."""
    replay_file = None
    if save_replay:
        replay_file = f"replay_{policy['step']:09d}.npz"
        replay.save(ckpt_dir / replay_file)
    last = ckpt_dir / "last.pt"
    atomic_save(policy | state | {"replay_file": replay_file}, last)
    for old in ckpt_dir.glob("replay_*.npz"):
        if old.name != replay_file:
            old.unlink()
    return last


def read_checkpoint(path: Path, replay) -> dict:
    """The checkpoint ``path`` (``write_checkpoint``'s), with its replay file loaded into ``replay``
    and cut there: the episodes it was collecting are gone, new ones start."""
    from .agent.policy import load_checkpoint as load_policy_file

    ck = load_policy_file(path)
    if ck["replay_file"]:
        f = path.parent / ck["replay_file"]
        if not f.is_file():
            raise FireUGVError(f"{path}: its replay buffer {f} is missing")
        replay.load(f)
        replay.cut()
    return ck


def score(row: dict) -> tuple:
    """An ``eval.csv`` row's rank: extinguishing, then navigation success; return breaks ties."""
    return (row["ext_success"], row["nav_success"], row["return"])


def kept_best(out: Path) -> tuple:
    """The score to beat on resume: ``out/best.pt``'s own. It is the one record of the best
    evaluation (a checkpoint's copy would miss one that the killed process made after it)."""
    from .agent.policy import load_checkpoint as load_policy_file

    if not (out / "best.pt").is_file():
        return NO_SCORE
    return score(load_policy_file(out / "best.pt")["eval"])
