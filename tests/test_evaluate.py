"""fireugv evaluate end to end on a tiny budget, and its statistics against hand computations."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import ROOT

from fireugv.cli import main
from fireugv.config import EnvConfig
from fireugv.errors import FireUGVError
from fireugv.evaluate import compare, make_policy, mean_ci, wilson


def test_evaluate_two_policies_writes_results_tables_plots_and_recordings(tmp_path, capsys):
    out = tmp_path / "eval"
    rc = main(["evaluate", "--policy", "astar", "--vs", "random", "--maps", str(ROOT / "maps" / "train" / "rooms_a.yaml"),
               "--episodes", "2", "--seed", "3", "--max-steps", "12", "--workers", "1", "--out", str(out), "--record"])  # fmt: skip
    assert rc == 0
    res = json.loads((out / "results.json").read_text())
    for p in ("astar", "random"):
        for key in ("nav_success", "ext_success", "tte_mean", "collisions_per_episode", "episodes"):
            assert key in res[p]
        assert res[p]["episodes"] == 2 and "nav_success_ci" in res[p]
    assert {"tte_t_test", "nav_success_chi2", "ext_success_chi2"} <= set(res["tests"])
    eps = json.loads((out / "episodes.json").read_text())
    seeds = {p: sorted(e["seed"] for e in eps if e["policy"] == p) for p in ("astar", "random")}
    assert seeds["astar"] == seeds["random"] == [3, 4], "the same episodes for both policies"
    assert (out / "metrics.png").stat().st_size > 1000 and list(out.glob("trajectories_*.png"))
    assert len(list(out.glob("*.rrd"))) == 4
    assert "| astar | 2 |" in capsys.readouterr().out


def test_record_k_keeps_each_policys_first_k_episodes(tmp_path):
    out = tmp_path / "eval"
    rc = main(["evaluate", "--policy", "astar", "--vs", "random", "--maps", str(ROOT / "maps" / "train" / "rooms_a.yaml"),
               "--episodes", "2", "--max-steps", "5", "--workers", "1", "--out", str(out), "--record", "1"])  # fmt: skip
    assert rc == 0
    assert sorted(p.name for p in out.glob("*.rrd")) == ["astar_ep000.rrd", "random_ep000.rrd"]


def test_bad_policy_name_is_a_clear_error():
    with pytest.raises(FireUGVError, match="expected one of astar, astar_paper, astar_fallback, astar_viewpoint, .*random"):
        make_policy("greedy", 0)
    with pytest.raises(FireUGVError, match="nope.yaml: file not found"):
        make_policy("nope.yaml", 0)
    with pytest.raises(FireUGVError, match="runs/x/best.pt: checkpoint not found"):
        make_policy("runs/x/best.pt", 0)


def test_a_heuristic_yaml_names_its_belief_source(tmp_path):
    from fireugv.evaluate import belief_source

    fires = tmp_path / "fires.yaml"
    fires.write_text("belief: fires\nclearance: 0.6\n")
    plain = tmp_path / "plain.yaml"
    plain.write_text("clearance: 0.6\n")
    assert belief_source(str(fires)) == "fires" and belief_source(str(plain)) == "sensors"
    assert make_policy(str(fires), 0).cfg.clearance == 0.6
    bad = tmp_path / "bad.yaml"
    bad.write_text("belief: truth\n")
    with pytest.raises(FireUGVError, match="bad.yaml: belief: 'truth', expected one of sensors"):
        make_policy(str(bad), 0)


def test_statistics():
    lo, hi = wilson(8, 10)
    assert lo == pytest.approx(0.4902, abs=1e-3) and hi == pytest.approx(0.9433, abs=1e-3)
    m, (a, b) = mean_ci([1.0, 2.0, 3.0, 4.0])
    assert m == 2.5 and a == pytest.approx(2.5 - 3.182 * np.std([1, 2, 3, 4], ddof=1) / 2, abs=1e-3)
    ea = [
        {"tte_at_limit_s": t, "nav_success": True, "ext_success": True}
        for t in (10.0, 12.0, 11.0, 9.0)
    ]
    eb = [
        {"tte_at_limit_s": t, "nav_success": s, "ext_success": s}
        for t, s in ((30.0, False), (28.0, True), (31.0, False), (29.0, False))
    ]
    t = compare(ea, eb)
    assert t["tte_t_test"]["t"] < 0 and t["tte_t_test"]["p"] < 0.01
    assert 0 < t["ext_success_chi2"]["p"] < 1


def test_episodes_are_spread_evenly_over_the_maps_for_every_policy(tmp_path):
    from fireugv.evaluate import evaluate

    maps = ROOT / "maps" / "val"
    res = evaluate(["random", "astar"], maps, 6, 0, tmp_path, workers=1, progress=False,
                   config=EnvConfig(max_steps=2))  # fmt: skip
    eps = json.loads((tmp_path / "episodes.json").read_text())
    order = ["cross_a", "twin_halls_a", "z_corridor_a"]  # the sorted files' maps
    for p in ("random", "astar"):
        mine = sorted((e for e in eps if e["policy"] == p), key=lambda e: e["seed"])
        assert [e["map"] for e in mine] == [order[i % 3] for i in range(6)]
        assert {m: r["episodes"] for m, r in res[p]["per_map"].items()} == dict.fromkeys(order, 2)
    assert res["meta"]["protocol"] == "balanced"
    assert "| cross_a | 2: " in (tmp_path / "results.md").read_text(), "the per-map table counts"


def test_every_failed_episode_has_a_stage_and_the_counts_add_up(tmp_path):
    from fireugv.evaluate import evaluate
    from fireugv.failures import CATEGORIES

    res = evaluate(["random"], ROOT / "maps" / "val", 3, 0, tmp_path, workers=1, progress=False,
                   config=EnvConfig(max_steps=3))  # fmt: skip
    eps = json.loads((tmp_path / "episodes.json").read_text())
    assert all(e["failure"] in CATEGORIES for e in eps), "3 random steps put no fire out"
    assert sum(res["random"]["failures"].values()) == 3
    assert "never in view" in (tmp_path / "results.md").read_text()
