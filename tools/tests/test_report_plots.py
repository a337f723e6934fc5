"""The plots of the generated reports (issue 20, item 4): each generator writes its PNG(s) into
img/ beside the report and links them with a relative Markdown image link; the PNGs are valid
images of nonzero size, small, and the same bytes for the same numbers. Tiny real runs where
the generator allows it, fixed synthetic rows otherwise."""
from __future__ import annotations

import os
import re
import types

import pytest
from PIL import Image

from amrtools import (bench_core, eval_planner, fleet_bench, make_results, report_plots,
                      robustness)
from amrtools.paths import REPO

CASE_A_SCN = os.path.join(REPO, "maps", "scenarios", "case_a.yaml")
LINK = re.compile(r"!\[[^\]]+\]\((img/[^)]+\.png)\)")


def linked_images(md_path: str) -> list[str]:
    """The images a report links, as paths; each must be a valid PNG of nonzero size."""
    with open(md_path, encoding="utf-8") as f:
        rels = LINK.findall(f.read())
    paths = [os.path.join(os.path.dirname(md_path), r) for r in rels]
    for p in paths:
        assert_png(p)
    return paths


def assert_png(path: str) -> None:
    assert os.path.isfile(path) and os.path.getsize(path) > 0, path
    assert os.path.getsize(path) < 200_000, (path, os.path.getsize(path))
    with Image.open(path) as im:
        assert im.format == "PNG"
        w, h = im.size
        im.verify()
    assert w > 100 and h > 100, (path, w, h)


def test_save_writes_beside_the_report_and_links_relative(tmp_path) -> None:
    out = str(tmp_path / "rep" / "thing.md")

    def draw() -> str:
        fig, ax = report_plots.new_figure(4, 3)
        ax.plot([1, 2, 3], [3, 1, 2], label="a")
        ax.legend()
        return report_plots.save(fig, out, "curve", "a curve")

    link = draw()
    assert link == "![a curve](img/thing_curve.png)"
    png = tmp_path / "rep" / "img" / "thing_curve.png"
    assert_png(str(png))
    first = png.read_bytes()
    assert b"Software" not in first and b"matplotlib" not in first
    draw()
    assert png.read_bytes() == first, "the same figure must give the same bytes"
    # a report on stdout gets no image and no link
    fig, _ = report_plots.new_figure(2, 2)
    assert report_plots.save(fig, "-", "x", "x") == ""


def test_ecdf_counts_failures() -> None:
    xs, ys = report_plots.ecdf([0.3, 0.1], total=4)
    assert xs == [0.1, 0.3] and ys == [0.25, 0.5]
    assert report_plots.ecdf([], 3) == ([], [])


def test_robustness_plot_from_rows(tmp_path) -> None:
    ok = robustness.Row(fault="none", runs=2, arrived=2, max_final_error=0.001,
                        max_cross_track=0.002)
    bad = robustness.Row(fault="drop 0.2 + delay 5", runs=2, arrived=1, max_final_error=5.0,
                         max_cross_track=0.12, collisions_sim=1, collisions_ref=1,
                         failures=["seed 2: fault, final error 5.000 m"])
    out = str(tmp_path / "robustness.md")
    image = robustness.plot([("alone", [ok]), ("together", [bad])], out)
    text = robustness.markdown([ok], [bad], 2, 0.1, "cmd", image=image)
    with open(out, "w", encoding="utf-8") as f:
        f.write(text)
    assert [os.path.basename(p) for p in linked_images(out)] == ["robustness_faults.png"]
    assert robustness.plot([("alone", [ok])], "-") == ""


def test_robustness_main_one_seed(amr_sim: str, tmp_path) -> None:
    out = tmp_path / "robustness.md"
    assert robustness.main(["--amr-sim", amr_sim, "--seeds", "1", "--out", str(out)]) == 0
    assert len(linked_images(str(out))) == 1


def test_eval_planner_report_links_its_ecdf(tmp_path, fake_sim) -> None:
    out = tmp_path / "quality.md"
    rc = eval_planner.main(["--amr-sim", fake_sim("ref"), "--out", str(out),
                            "--suite-dir", str(tmp_path / "suite"), "--maps-per-kind", "1",
                            "--seeds", "2", "--kinds", "rects,utrap"])
    assert rc == 0
    assert [os.path.basename(p) for p in linked_images(str(out))] == ["quality_ratio.png"]


def test_eval_planner_plot_per_algorithm_with_failures(tmp_path) -> None:
    runs = []
    for algo, ratio in (("pso:paper", 1.2), ("default", 1.0)):
        for seed in range(4):
            r = eval_planner.Run("m.yaml", "rects", 0.15, seed, algo, 7.0, 6.99)
            r.status = "ok" if seed or algo == "default" else "no_path"
            r.ratio = ratio + 0.01 * seed if r.status == "ok" else None
            runs.append(r)
    image = eval_planner.plot(runs, ["pso:paper", ""], ["rects"], [0.15], str(tmp_path / "q.md"))
    assert image == "![distribution of L/L* per algorithm](img/q_ratio.png)"
    assert_png(str(tmp_path / "img" / "q_ratio.png"))


def synthetic_curves() -> list[make_results.Curves]:
    hist = {a: [[30.0 - i * 0.2 - s for i in range(100)] for s in range(3)]
            for a in make_results.SWARMS}
    return [make_results.Curves("case_a", 7.38, hist, {"pso": (73, 7.5)}),
            make_results.Curves("case_b#0", 4.41, hist, {})]


def test_results_convergence_plot_is_linked(tmp_path) -> None:
    out = str(tmp_path / "results.md")
    curves = synthetic_curves()
    figure = make_results.convergence_section(curves, make_results.plot_convergence(curves, out))
    make_results.write_report([], [], 3, out, "make results", 1.0, figure=figure)
    assert [os.path.basename(p) for p in linked_images(out)] == ["results_convergence.png"]
    assert make_results.convergence_section([], "") == []


def test_results_convergence_from_real_plans(amr_sim: str) -> None:
    curves = make_results.convergence(amr_sim, CASE_A_SCN, 1)
    assert [c.problem for c in curves] == ["case_a"]
    h = curves[0].histories
    assert sorted(h) == sorted(make_results.SWARMS)
    for runs in h.values():
        assert len(runs) == 1 and len(runs[0]) == 100
        assert all(b <= a + 1e-9 for a, b in zip(runs[0], runs[0][1:])), "best cost never rises"
    assert curves[0].paper["hfamcpso"] == (50, pytest.approx(7.37399))


def test_bench_core_plots_from_rows(tmp_path) -> None:
    def row(n: int, paper: bool, ms: float, cg: bool = True) -> dict:
        return {"n": n, "paper": paper, "plan_ms": ms, "wall_ms": ms + 3, "rss_kib": 1000,
                "json": {"evaluations": 5050, "success": True, "length": 7.4},
                "cg": {"total": int(ms * 5e6), "incl": {}} if cg else None}

    growth = {"map": [row(n, False, n / 50) for n in (64, 128, 256)] + [row(512, False, 12, False)],
              "particles": [row(n, p, n / 7) for p in (False, True) for n in (10, 30, 50)],
              "waypoints": [row(k, True, k * 1.5) for k in (2, 6, 26)]}
    out = str(tmp_path / "performance_core.md")
    assert bench_core.plot_growth(growth, out) == (
        "![plan time and instructions against map size, particles and waypoints]"
        "(img/performance_core_growth.png)")
    case = [dict(row(0, p, 6.0), algo=a) for a in ("pso", "hfamcpso") for p in (False, True)]
    assert bench_core.plot_case_a(case, out).endswith("(img/performance_core_case_a.png)")
    for name in ("performance_core_growth.png", "performance_core_case_a.png"):
        assert_png(str(tmp_path / "img" / name))
    assert bench_core.plot_growth({}, out) == ""


def test_bench_core_report_links_its_plots(amr_sim: str, tmp_path) -> None:
    out = tmp_path / "perf.md"
    rc = bench_core.main(["--amr-sim", amr_sim, "--out", str(out), "--work", str(tmp_path / "w"),
                          "--case-a", os.path.join(REPO, "maps", "case_a.yaml"),
                          "--algos", "hfamcpso", "--runs", "1", "--growth-runs", "1",
                          "--map-sizes", "64,96", "--particles", "4,8", "--waypoints", "2,3",
                          "--no-callgrind"])
    assert rc == 0
    assert sorted(os.path.basename(p) for p in linked_images(str(out))) == [
        "perf_case_a.png", "perf_growth.png"]


def test_fleet_bench_times_plot_from_rows(tmp_path) -> None:
    def run(name: str, mode: str, makespan: float) -> fleet_bench.Run:
        return fleet_bench.Run(name, mode, 2, 2, 0, 0, 0, 0, 0, 0.5, 0.3, makespan,
                               2 * makespan - 1, 10, 0, 0, 0, 0, 0, True, 0.1)

    runs = [run(n, m, t) for n, t in (("case_b", 17.2), ("fleet_door_cross", 39.2))
            for m in ("one process", "one process, 10% dropped")]
    central = [types.SimpleNamespace(problem=types.SimpleNamespace(name=n),
                                     best=types.SimpleNamespace(makespan=t, sum_arrival=2 * t),
                                     lower_makespan=lb, lower_sum=lb and 2 * lb)
               for n, t, lb in (("case_b", 11.8, None), ("fleet_door_cross", 22.6, 19.8))]
    out = str(tmp_path / "fleet_bench.md")
    assert fleet_bench.plot_times(runs, central, out).endswith("(img/fleet_bench_times.png)")
    assert_png(str(tmp_path / "img" / "fleet_bench_times.png"))
    assert fleet_bench.plot_times(runs, [], out) == ""


def test_fleet_bench_tracks_of_a_real_run(amr_sim: str, tmp_path) -> None:
    r = fleet_bench.run_scenario(amr_sim, "fleet_parked_goal", False, 0.0, str(tmp_path))
    assert sorted(r.tracks) == [0, 1] and all(len(t) > 10 for t in r.tracks.values())
    out = str(tmp_path / "fleet_bench.md")
    with open(out, "w", encoding="utf-8") as f:
        f.write(fleet_bench.report([r], (), out, tracks_of="fleet_parked_goal"))
    assert [os.path.basename(p) for p in linked_images(out)] == [
        "fleet_bench_tracks_fleet_parked_goal.png"]
    # the default scenario of the plot is not in this run: no image
    assert "img/" not in fleet_bench.report([r], (), out)


def test_bench_peers_planner_plot_from_rows(tmp_path) -> None:
    """performance.md (make bench-peers, not regenerated here): the anytime plot of section 2."""
    from amrtools.peers import report as peers_report
    from amrtools.peers.runner import Run

    prob = types.SimpleNamespace(name="case_a", lstar=7.38)
    ours = [Run("our default", "case_a", s, 5.0 + s, length=7.39, feasible=True) for s in range(3)]
    base = [Run("our astar", "case_a", 0, 2.0, length=8.0, feasible=True)]
    peers = [Run("OMPL RRT*", "case_a", s, 1000.0, length=7.6, feasible=True,
                 events=[(20.0 + s, 9.0), (300.0, 7.8), (900.0, 7.6)]) for s in range(3)]
    out = str(tmp_path / "performance.md")
    image = peers_report.plot_planners([prob], {"case_a": (ours, base, peers)}, out)
    assert image.endswith("(img/performance_planners.png)")
    assert_png(str(tmp_path / "img" / "performance_planners.png"))
    assert peers_report.plot_planners([prob], {}, out) == ""


def test_bench_maps_plot_from_stats(tmp_path) -> None:
    """planner_real_maps.md (make bench-maps, 28 min, not regenerated here): the MovingAI plot."""
    from amrtools import bench_maps

    def stats(ratios: list[float], ms: float) -> bench_maps.AlgoStats:
        return bench_maps.AlgoStats(run=len(ratios) + 1, ok=len(ratios), ratio=ratios,
                                    ms=[ms] * len(ratios))

    per_map = [(name, {"default": stats([1.0, 1.0, 1.003], 2.0), "astar": stats([1.06, 1.08], 0.5),
                       "visgraph": stats([1.0, 1.0], 12.0)}) for name in ("den520d", "room-64-64-8")]
    totals = {a: stats([r for _, st in per_map for r in st[a].ratio], 1.0) for a in per_map[0][1]}
    out = str(tmp_path / "planner_real_maps.md")
    assert bench_maps.plot_movingai(per_map, totals, out).endswith("(img/planner_real_maps_movingai.png)")
    assert_png(str(tmp_path / "img" / "planner_real_maps_movingai.png"))
    assert bench_maps.plot_movingai([], totals, out) == ""
