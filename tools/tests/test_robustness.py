"""amrtools.robustness: the table and its explanations; a short real run of each fault case."""
from __future__ import annotations

import pytest

from amrtools import robustness


def test_every_row_that_fails_is_explained_or_flagged() -> None:
    ok = robustness.Row(fault="none", runs=2, arrived=2)
    bad = robustness.Row(fault="drop 0.2 + delay 5", runs=2, arrived=2, collisions_sim=1,
                         collisions_ref=1)
    new = robustness.Row(fault="something new", runs=2, arrived=1,
                         failures=["seed 2: fault, final error 1.000 m"])
    text = robustness.markdown([ok], [bad, new], 2, 0.1, "cmd")
    assert "| none | 2 | 2 |" in text
    assert robustness.WHY["drop 0.2 + delay 5"] in text
    # a failing row nobody explained is called a regression, never hidden
    assert "**something new** (1/2 arrived, 0 colliding): not explained: a regression" in text
    assert "seed 2: fault" in text


def test_cases_name_known_options() -> None:
    names = [c[0] for c in robustness.FAULTS + robustness.MORE]
    assert len(names) == len(set(names))
    for _, specs, extra in robustness.FAULTS + robustness.MORE:
        for s in specs:
            assert s.split("=")[0] in {"slip", "noise", "drop", "delay", "saturate"}
        assert all(not e.startswith("--") or e in {"--actuation-delay", "--pose-filter",
                                                   "--motor-limit", "--odometry"}
                   for e in extra)


@pytest.mark.parametrize("case", [c for c in robustness.FAULTS], ids=lambda c: c[0])
def test_each_fault_alone_arrives_clear_one_seed(amr_sim: str, case: robustness.Case,
                                                 tmp_path) -> None:
    rows = robustness.evaluate(amr_sim, 1, 0.10, [case])
    r = rows[0]
    assert (r.arrived, r.collisions_sim, r.collisions_ref) == (1, 0, 0), r


def test_uncompensated_delay_drifts_and_replans(amr_sim: str) -> None:
    # the odometry shows the untold delay as lost commands (the lossy mode's
    # gain 0.3 is stable under it), but the robot still drifts off and replans,
    # which the compensated delay never does
    case = next(c for c in robustness.MORE if c[0] == "delay 1, not compensated")
    r = robustness.evaluate(amr_sim, 1, 0.10, [case])[0]
    assert r.replans > 0 and r.actuation_delay == 0
    comp = next(c for c in robustness.FAULTS if c[0] == "delay 1")
    r = robustness.evaluate(amr_sim, 1, 0.10, [comp])[0]
    assert (r.replans, r.actuation_delay, r.max_cross_track < 1e-4) == (0, 1, True), r


def test_other_gain_rows_name_the_gain() -> None:
    rows = robustness.at_gain(0.5)
    assert all(n.endswith(", gain 0.5") and e[-2:] == ["--tracker-gain", "0.5"]
               for n, _, e in rows)
    assert {n for n, _, _ in rows} >= {"drop 0.2, gain 0.5", "drop 0.2 + delay 5, gain 0.5"}


def test_known_motor_limit_is_what_fixes_saturation_with_delay(amr_sim: str) -> None:
    told = next(c for c in robustness.MORE if c[0] == "saturate 0.35 + delay 2")
    not_told = next(c for c in robustness.MORE
                    if c[0] == "saturate 0.35 + delay 2, limit not told")
    r = robustness.evaluate(amr_sim, 1, 0.10, [told])[0]
    assert (r.arrived, r.collisions_sim, r.collisions_ref, r.replans) == (1, 0, 0, 0), r
    # not told, the encoders show the clipping: the lossy mode slows the
    # reference down under the delay, so the robot arrives, but later
    r2 = robustness.evaluate(amr_sim, 1, 0.10, [not_told])[0]
    assert r2.arrived == 1 and r2.arrival_s[0] > r.arrival_s[0] + 1.0, (r, r2)
