"""amrtools.bench_maps: its independent collision check against hand-made
paths, and a short run on one public map (every path it reports checked)."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest

from amrtools import amrmap, bench_maps
from amrtools.paths import REPO


def two_blocks() -> amrmap.GridMap:
    """10 x 10 cells of 1 m; cells (3, 3) and (4, 4) occupied: a diagonal pinch
    at (4, 4); cells (6..7, 2) occupied side by side (a shared edge)."""
    occ = np.zeros((10, 10), dtype=bool)
    occ[3, 3] = occ[4, 4] = True
    occ[2, 6] = occ[2, 7] = True
    return amrmap.GridMap(occ=occ, resolution=1.0, origin=(0.0, 0.0))


def test_check_at_zero_clearance() -> None:
    chk = bench_maps.Checker(two_blocks(), 0.0)
    assert chk.violation([[0.5, 0.5], [9.5, 0.5]]) == 0.0                # free
    assert chk.violation([[3.0, 5.0], [5.0, 3.0]]) == 0.0                # through the pinch
    assert chk.violation([[3.0, 3.0], [3.0, 4.0]]) == 0.0                # along a cell's edge
    assert chk.violation([[3.2, 3.5], [3.8, 3.5]]) > 0.0                 # through a cell
    assert chk.violation([[7.0, 2.0], [7.0, 3.0]]) > 0.0                 # along the shared edge
    assert chk.violation([[0.5, 0.5], [10.5, 0.5]]) == math.inf          # off the map


def test_check_with_clearance() -> None:
    chk = bench_maps.Checker(two_blocks(), 0.3)
    assert chk.violation([[0.5, 0.5], [9.5, 0.5]]) == 0.0
    assert chk.violation([[0.5, 5.3], [2.7, 5.3]]) == 0.0                # 1.3 m from the cells
    assert chk.violation([[2.0, 3.5], [2.75, 3.5]]) > 0.0                # 0.25 from cell (3, 3)
    assert chk.violation([[0.2, 5.0], [2.0, 5.0]]) == math.inf           # 0.2 from the border


def test_tolerance_grows_with_the_coordinates() -> None:
    g = two_blocks()
    assert bench_maps.tolerance(g) == 1e-5
    big = amrmap.GridMap(occ=np.zeros((481, 530), dtype=bool), resolution=1.0, origin=(0.0, 0.0))
    assert bench_maps.tolerance(big) == pytest.approx(4 * 530 * 2.0 ** -23)


def test_short_run_on_a_public_map(amr_sim: str, tmp_path) -> None:
    maps = tmp_path / "maps"
    (maps / "movingai").mkdir(parents=True)
    (maps / "ros").mkdir()
    for f in ("warehouse-10-20-10-2-1.map", "warehouse-10-20-10-2-1-random-1.scen"):
        os.symlink(os.path.join(REPO, "maps", "movingai", f), maps / "movingai" / f)
    for f in ("turtlebot3_world.yaml", "turtlebot3_world.pgm"):
        os.symlink(os.path.join(REPO, "maps", "ros", f), maps / "ros" / f)
    out = tmp_path / "report.md"
    rc = bench_maps.main(["--amr-sim", amr_sim, "--maps", str(maps), "--out", str(out),
                          "--work", str(tmp_path / "w"), "--limit", "20", "--ros-queries", "4",
                          "--every", "1"])
    assert rc == 0
    text = out.read_text()
    assert "| warehouse-10-20-10-2-1 | 161 x 63 | default | 20/20 | 0 | 0 |" in text
    assert "| every path collision-free by the independent check | default 0, A* 0," in text
    assert "20 of 20 entries (1 maps)" in text
    assert "| turtlebot3_world | 384 x 384 @ 0.05 m | default |" in text
    # the MovingAI plot beside the report, linked relative (tools/tests/test_report_plots.py)
    assert "![L/L* and plan time of the planners on the MovingAI maps](img/report_movingai.png)" in text
    assert (tmp_path / "img" / "report_movingai.png").stat().st_size > 0
