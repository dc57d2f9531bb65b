"""Simulating a plan from Python: the gate's verdict, the recorded arrays and the report folder
`sim` writes."""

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
