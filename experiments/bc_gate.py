"""The offline gate before a long DQN run: can the Q-network, from a given observation, imitate the
teacher well enough to drive?

    python experiments/bc_gate.py                       # every channel set, results/bc_gate/
    python experiments/bc_gate.py --sets paper coarse+search --train-episodes 8 --val-episodes 3 \\
        --steps 300 --out /tmp/gate                     # a quick look

1. The teacher (the run config's heuristic, the DQN's demonstrator: ``configs/main.yaml``) drives
   ``--train-episodes`` episodes on maps/train and ``--val-episodes`` fresh ones on maps/val
   (episode i on map i mod n, as the evaluation does); every state is kept with every channel and
   vector input ``fireugv.channels`` draws, and the teacher's action.
2. For each channel set, the Q-network of that many input channels and vector inputs
   (``fireugv.agent.networks.QNetwork``) is fitted to the teacher's actions on the maps/train states
   (behaviour cloning: cross-entropy on the Q-values, Adam, ``--steps`` batches of 64).
3. On the maps/val states (and, beside them, on the states it was fitted to) it reports (a) agreement: how often its action, among those the forward
   shield allows, is the teacher's; and (b) closed loop: the cloned network drives the same maps/val
   episodes greedily (with the shield) and its navigation and extinguishing success is set beside
   the teacher's.
4. ``--dagger K``: K rounds of DAgger (Ross et al. 2011) after that: the clone drives
   ``--train-episodes`` new maps/train episodes, the teacher labels every state it visits, and the
   network is fitted again on all the states so far; each round is a row.

A channel set passes the gate at agreement >= 90 % and closed-loop navigation >= 80 % of the
teacher's; a DQN is trained only on a set that passes. maps/train and maps/val only.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from fireugv.executors import Failure, InlinePool, ProcessPool

ROOT = Path(__file__).resolve().parents[1]
ALL_CHANNELS = ("occupancy", "heat", "coarse_occupancy", "coarse_heat", "coarse_unsearched", "trail")
ALL_VECTOR = ("velocity", "prev_action", "time_left")
SETS = {
    "paper": (("occupancy", "heat"), ("velocity",)),
    "paper+vector": (("occupancy", "heat"), ALL_VECTOR),
    "coarse": (("occupancy", "heat", "coarse_occupancy", "coarse_heat"), ALL_VECTOR),
    "coarse+search": (ALL_CHANNELS, ALL_VECTOR),
    "coarse+search+cost": ((*ALL_CHANNELS, "cost_to_go"), ALL_VECTOR),
}
VAL_SEED = 300_000  # maps/val episodes of the gate: seeds no training run or other script uses
DAGGER_SEED = 400_000  # maps/train episodes of DAgger round k: DAGGER_SEED * k + i
AGREEMENT, CLOSED_LOOP = 0.90, 0.80  # the gate
GENERATED_SEED = 10_000  # --generated layouts: seeds no shipped map uses


def generate_train_maps(n: int, folder: Path) -> str:
    """``n`` new layouts of the train kinds (kind i mod 5, seed ``GENERATED_SEED + i``) in ``folder``."""
    from fireugv.sim.mapgen import TRAIN_KINDS, generate, write_map

    for i in range(n):
        kind = TRAIN_KINDS[i % len(TRAIN_KINDS)]
        write_map(generate(kind, GENERATED_SEED + i, name=f"gen_{kind}_{i}"), folder / f"gen_{i:03d}.yaml")
    return str(folder)


def run_config(config: str, channels=(*ALL_CHANNELS, "cost_to_go"), vector=ALL_VECTOR,
               max_steps: int = 0):
    """The run config with the observation's channels and vector inputs set (and the episodes'
    length, when ``max_steps``)."""
    from fireugv.train import load_run_config

    cfg = load_run_config(config)
    obs = dataclasses.replace(cfg.env.observation, channels=tuple(channels), vector=tuple(vector))
    env = dataclasses.replace(cfg.env, observation=obs, max_steps=max_steps or cfg.env.max_steps)
    return dataclasses.replace(cfg, env=env)


def drive(job: dict) -> dict:
    """One episode, driven by the teacher or (``job["policy"]``: a policy file) by the cloned
    network through ``fireugv.agent.policy.DQNPolicy`` (greedy among the actions its shield
    allows). With ``job["keep"]`` every state is kept with every observation key and labelled with
    the teacher's action there; under a clone the teacher follows along on the same belief
    (DAgger, Ross et al. 2011)."""
    import gymnasium as gym

    import fireugv  # noqa: F401
    from fireugv.agent.heuristic import make_heuristic
    from fireugv.agent.policy import DQNPolicy

    cfg = job["cfg"]
    env = gym.make("FireUGV-v0", maps=job["maps"], config=cfg.env)
    u = env.unwrapped
    clone = DQNPolicy(job["policy"], epsilon=0.0) if job.get("policy") else None
    teacher = make_heuristic(cfg.heuristic) if job["keep"] or clone is None else None
    names = [s.name for s in u.specs]
    obs, info = env.reset(seed=job["seed"], options={"map": names[job["episode"] % len(names)]})
    if teacher is not None:
        teacher.reset()
    states, labels = {k: [] for k in obs}, []
    while True:
        label = teacher.act(obs, u.belief()) if teacher is not None else None
        if job["keep"]:
            labels.append(label)
            for k, v in obs.items():
                states[k].append(v)
        obs, _, terminated, truncated, info = env.step(label if clone is None else clone.act(obs))
        if terminated or truncated:
            break
    env.close()
    out = {"nav": bool(info["reached_fire"]), "ext": bool(terminated), "map": info["map"]}
    if job["keep"]:
        out |= {"states": {k: np.stack(v) for k, v in states.items()}, "action": np.array(labels)}
    return out


def episodes(pool, cfg, maps: str, seeds: range, keep: bool, policy: str | None = None) -> list[dict]:
    """``drive`` over the episodes of ``seeds`` (episode i on map i mod n), in seed order; a failed
    episode stops the gate with its message."""
    jobs = [{"cfg": cfg, "maps": maps, "seed": seed, "episode": i, "keep": keep, "policy": policy}
            for i, seed in enumerate(seeds)]  # fmt: skip
    done = {}
    for job, value in pool.map(drive, jobs):
        if isinstance(value, Failure):
            raise SystemExit(f"bc_gate: episode {job['episode']} on {maps} failed: {value.error}")
        done[job["episode"]] = value
    return [done[i] for i in range(len(jobs))]


def make_pool(workers: int):
    """The evaluation's pools: ``workers`` processes, or this one for ``--workers 1``."""
    from fireugv.evaluate import _one_thread

    return InlinePool() if workers == 1 else ProcessPool(workers, _one_thread)


def stack(episodes: list[dict], channels, vector) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(grid [N, C, S, S] uint8, vector [N, V] float32, action [N]) of a channel set."""
    grid = np.concatenate([np.stack([e["states"][c] for c in channels], axis=1) for e in episodes])
    vec = np.concatenate([np.concatenate([e["states"][v] for v in vector], axis=1) for e in episodes])
    return grid, vec.astype(np.float32), np.concatenate([e["action"] for e in episodes])


def fit(cfg, grid, vec, action, steps: int, seed: int, lr: float = 3e-4):
    """The Q-network fitted to the teacher's actions (Q-values as logits)."""
    import torch

    from fireugv.agent.policy import build_network

    torch.manual_seed(seed)
    net = build_network(cfg.dqn, cfg.env.observation)
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    rng = np.random.default_rng(seed)
    g, v, a = torch.from_numpy(grid), torch.from_numpy(vec), torch.from_numpy(action).long()
    for _ in range(steps):
        idx = torch.from_numpy(rng.integers(len(a), size=64))
        loss = torch.nn.functional.cross_entropy(net(g[idx], v[idx]), a[idx])
        opt.zero_grad()
        loss.backward()
        opt.step()
    net.eval()
    return net


def save_policy(net, cfg, path: Path) -> str:
    """The cloned network as a policy file (``fireugv evaluate --policy`` reads it too)."""
    import torch

    from fireugv.checkpoint import policy_dict

    torch.save(policy_dict(net.state_dict(), cfg, 0), path)
    return str(path)


def agreement(policy: str, grid, vec, action) -> float:
    """Share of states where the policy's greedy action (among those its shield allows) is the
    teacher's."""
    from fireugv.agent.policy import DQNPolicy

    pol, hits = DQNPolicy(policy, epsilon=0.0), 0
    for i in range(0, len(action), 512):
        hits += int((pol.greedy(grid[i : i + 512], vec[i : i + 512]) == action[i : i + 512]).sum())
    return hits / max(1, len(action))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default=str(ROOT / "configs" / "main.yaml"), help="run config (teacher, network)")
    ap.add_argument("--sets", nargs="+", default=list(SETS), choices=list(SETS), help="channel sets")
    ap.add_argument("--train-episodes", type=int, default=30, help="teacher episodes on maps/train")
    ap.add_argument("--train-maps", default=str(ROOT / "maps" / "train"),
                    help="folder of maps the teacher's fitted episodes run on (default maps/train)")
    ap.add_argument("--generated", type=int, default=0, metavar="N",
                    help="fit on N new layouts of the train kinds instead (fireugv.sim.mapgen, "
                    f"seeds {GENERATED_SEED} + i, written to a temporary folder)")  # fmt: skip
    ap.add_argument("--val-episodes", type=int, default=12, help="fresh teacher and closed-loop episodes on maps/val")
    ap.add_argument("--steps", type=int, default=4000, help="behaviour-cloning batches of 64")
    ap.add_argument("--max-steps", type=int, default=0, help="episode length (default: the config's)")
    ap.add_argument("--dagger", type=int, default=0,
                    help="DAgger rounds: the clone drives --train-episodes more maps/train episodes, the teacher labels them, refit")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "results" / "bc_gate"))
    args = ap.parse_args(argv)
    for flag in ("train_episodes", "val_episodes", "steps", "workers"):
        if getattr(args, flag) < 1:
            ap.error(f"--{flag.replace('_', '-')}: expected at least 1")
    import torch

    torch.set_num_threads(max(1, args.workers))
    train_maps, val_maps = args.train_maps, str(ROOT / "maps" / "val")
    generated = tempfile.TemporaryDirectory() if args.generated else None
    if generated is not None:
        train_maps = generate_train_maps(args.generated, Path(generated.name))
    if Path(train_maps).resolve() in {(ROOT / "maps" / d).resolve() for d in ("val", "test")}:
        ap.error(f"--train-maps {train_maps}: expected maps other than maps/val and maps/test")
    if args.max_steps < 0 or args.dagger < 0:
        ap.error("--max-steps, --dagger: expected 0 or more")
    full = run_config(args.config, max_steps=args.max_steps)
    t0 = time.perf_counter()
    pool, tmp = make_pool(args.workers), tempfile.TemporaryDirectory()
    with tmp:
        train = episodes(pool, full, train_maps, range(args.seed, args.seed + args.train_episodes), True)
        val_seeds = range(VAL_SEED + args.seed, VAL_SEED + args.seed + args.val_episodes)
        val = episodes(pool, full, val_maps, val_seeds, True)
        t_collect = time.perf_counter() - t0
        teacher_nav = float(np.mean([e["nav"] for e in val]))
        teacher_ext = float(np.mean([e["ext"] for e in val]))
        rows = []
        for name in args.sets:
            channels, vector = SETS[name]
            cfg = run_config(args.config, channels, vector, args.max_steps)
            data, policy = list(train), None
            for k in range(args.dagger + 1):
                t1 = time.perf_counter()
                if k:  # the clone drives, the teacher labels, the data grows
                    seeds = range(DAGGER_SEED * k + args.seed, DAGGER_SEED * k + args.seed + args.train_episodes)
                    data += episodes(pool, cfg, train_maps, seeds, True, policy)
                fitted = stack(data, channels, vector)
                net = fit(cfg, *fitted, args.steps, args.seed)
                policy = save_policy(net, cfg, Path(tmp.name) / f"{name}_{k}.pt")
                agree_fit = agreement(policy, *fitted)  # against agree: how much is memorised
                agree = agreement(policy, *stack(val, channels, vector))
                loop = episodes(pool, cfg, val_maps, val_seeds, False, policy)
                nav = float(np.mean([e["nav"] for e in loop]))
                ext = float(np.mean([e["ext"] for e in loop]))
                passed = agree >= AGREEMENT and nav >= CLOSED_LOOP * teacher_nav
                states = int(sum(len(e["action"]) for e in data))
                rows.append({"set": name, "dagger": k, "channels": list(channels), "vector": list(vector),
                             "train_states": states, "agreement_fitted": agree_fit,
                             "agreement": agree, "nav": nav, "ext": ext,
                             "passed": bool(passed), "minutes": (time.perf_counter() - t1) / 60})  # fmt: skip
                print(f"{name} (DAgger {k}, {states} states): agreement {agree:.1%}, closed loop nav "
                      f"{nav:.0%} ext {ext:.0%} (teacher {teacher_nav:.0%} / {teacher_ext:.0%}): "
                      f"{'PASS' if passed else 'fail'}")  # fmt: skip
    train_states = int(sum(len(e["action"]) for e in train))
    val_states = int(sum(len(e["action"]) for e in val))
    res = {"settings": vars(args) | {"train_states": train_states, "val_states": val_states,
                                     "collect_minutes": t_collect / 60},
           "teacher": {"nav": teacher_nav, "ext": teacher_ext}, "rows": rows}  # fmt: skip
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "gate.json").write_text(json.dumps(res, indent=1))
    (out / "README.md").write_text(report(res))
    print(report(res))
    return 0


def _maps_name(settings: dict) -> str:
    """The fitted episodes' maps folder, relative to the repository when inside it."""
    if settings.get("generated"):
        return f"{settings['generated']} generated train-kind layouts"
    path = Path(settings.get("train_maps") or ROOT / "maps" / "train").resolve()
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def report(res: dict) -> str:
    s, t = res["settings"], res["teacher"]
    lines = [
        "# The offline gate: behaviour cloning of the teacher, per channel set",
        "",
        f"Teacher: the run config's heuristic (`{Path(s['config']).name}`), {s['train_episodes']} "
        f"episodes on {_maps_name(s)} ({s['train_states']} states) to fit on, {s['val_episodes']} fresh "
        f"maps/val episodes ({s['val_states']} states) to measure on; {s['steps']} batches of 64, "
        f"seed {s['seed']}. The teacher on those maps/val episodes: navigation {t['nav']:.0%}, "
        f"extinguishing {t['ext']:.0%}.",
        "",
        f"Gate: agreement >= {AGREEMENT:.0%} and closed-loop navigation >= {CLOSED_LOOP:.0%} of the "
        "teacher's.",
        "",
        "| channel set | grid channels | vector inputs | DAgger rounds | states fitted | agreement on them | agreement on maps/val states | closed-loop navigation | closed-loop extinguishing | gate |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in res["rows"]:
        fitted = f"{r['agreement_fitted']:.1%}" if "agreement_fitted" in r else "—"
        lines.append(f"| {r['set']} | {', '.join(r['channels'])} | {', '.join(r['vector'])} | "
                     f"{r.get('dagger', 0)} | {r.get('train_states', s['train_states'])} | {fitted} | {r['agreement']:.1%} | {r['nav']:.0%} | {r['ext']:.0%} | "
                     f"{'pass' if r['passed'] else 'fail'} |")  # fmt: skip
    cmd = (f"python experiments/bc_gate.py --train-episodes {s['train_episodes']} --val-episodes "
           f"{s['val_episodes']} --steps {s['steps']} --seed {s['seed']}")  # fmt: skip
    if s.get("generated"):
        cmd += f" --generated {s['generated']}"
    elif s.get("train_maps") and _maps_name(s) != "maps/train":
        cmd += f" --train-maps {_maps_name(s)}"
    if s.get("dagger"):
        cmd += f" --dagger {s['dagger']}"
    if s.get("max_steps"):
        cmd += f" --max-steps {s['max_steps']}"
    if s["sets"] != list(SETS):
        cmd += " --sets " + " ".join(s["sets"])
    lines += ["", f"Command: `{cmd}`", ""]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
