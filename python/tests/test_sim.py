"""Simulating a plan from Python: the gate's verdict, the recorded arrays and the report folder
`sim` writes."""

import json

import numpy as np

import redundant_plan as rp


def test_the_default_plan_passes_the_harness_and_writes_the_report(frame_plan, tmp_path):
    plan = frame_plan
    run = rp.simulate(plan)
    assert run.passed and run.failure is None
    assert run.peaks.shape == (3,) and 0.9 < run.peaks.max() <= 1.0
    assert run.summary["pass"] and run.summary["hand_speed"] == plan.hand_speed
    assert run.q.shape == (len(run.t), 3) and run.tau.shape == run.q.shape
    # 1 ms ticks over the plan's duration
    assert np.allclose(np.diff(run.t), 1e-3) and run.t[-1] >= plan.t[-1] - 1e-3
    folder = run.report(tmp_path / "run")
    for name in ["report.html", "fig8.csv", "fig8.svg", "summary.json"]:
        assert (tmp_path / "run" / name).is_file(), name
    assert str(folder).endswith("run")


def test_a_faster_plan_than_the_servo_holds_fails_the_gate():
    # at margin 0 the planned torques reach tau_lim itself: the servo's overshoot exceeds it
    plan = rp.plan(rp.Path.from_file("paths/frame.json"), method="ra0", margin=0.0)
    run = rp.simulate(plan)
    assert not run.passed
    assert run.failure["joint"] in {1, 2, 3} and run.peaks.max() > 1.0


def corner(line=0.006):
    """A corner of the frame: `line` m, a 5 mm arc through 90 degrees, `line` m (the Table I
    arm)."""
    return rp.Path.from_json(json.dumps({
        "name": "corner", "start": [0.25, -0.03], "heading_deg": 0.0,
        "segments": [{"line": line}, {"arc": {"radius": 0.005, "angle_deg": 90}}, {"line": line}],
    }))


def test_validate_finds_the_smallest_passing_margin_and_its_curve():
    trials = []
    # steep ramps: the default 2 m/s^2 would be most of the corner's samples
    v = rp.validate(corner(), margins=(0.0, 0.2), resolution=0.05, ramp_acceleration=8.0,
                    progress=lambda e, x: e == "trial" and trials.append(x))
    assert v.run.passed and v.plan.method == "optimal"
    margins, speeds, passed = v.curve()
    assert list(margins) == sorted(trials) and len(v.trials) == len(trials)
    # the plan validated is the fastest passing trial; every faster trial failed
    best = max(s for s, p in zip(speeds, passed) if p)
    assert v.plan.hand_speed == best
    assert all(not p for s, p in zip(speeds, passed) if s > best)
    # the largest margin is tried first, and plans no faster than the smallest
    assert trials[0] == 0.2 and speeds[-1] <= speeds[0] + 1e-3
