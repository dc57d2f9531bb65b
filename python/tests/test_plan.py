"""Planning from Python gives the CLI's plan, byte for byte; a plan's arrays, its check and its
round trip through a file."""

import json
from pathlib import Path

import numpy as np
import pytest

import redundant_plan as rp

ROOT = Path(__file__).resolve().parents[2]


def iiwa_corner(line=0.005):
    """The iiwa's path (its model, work frame and start) cut to one corner: a line of `line` m,
    a 10 mm arc of 90 degrees, a line of `line` m; JSON text."""
    spec = json.loads((ROOT / "paths/iiwa_frame.json").read_text())
    spec["name"] = "corner"
    spec["segments"] = [
        {"line": line},
        {"arc": {"radius": 0.01, "angle_deg": 90}},
        {"line": line},
    ]
    return json.dumps(spec)


def test_the_default_plan_is_the_clis_byte_for_byte(frame_plan, cli, tmp_path):
    out = tmp_path / "cli.json"
    run = cli("plan", "paths/frame.json", "-o", out, "--quiet")
    assert run.returncode == 0, run.stderr
    mine = tmp_path / "py.json"
    frame_plan.save(mine)
    assert mine.read_bytes() == out.read_bytes()
    assert frame_plan.to_json() == out.read_text()


def test_an_iiwa_plan_is_the_clis_byte_for_byte(cli, tmp_path):
    # a corner of the iiwa's path with steep ramps (the whole path takes about 40 s to plan)
    spec = tmp_path / "corner.json"
    spec.write_text(iiwa_corner())
    out = tmp_path / "cli.json"
    run = cli("plan", spec, "-o", out, "--quiet", "--ramp-acceleration", "8")
    assert run.returncode == 0, run.stderr
    robot = rp.Robot.from_file("models/iiwa14.xml")
    assert (robot.joints, robot.task) == (7, "pose")
    plan = rp.plan(rp.Path.from_file(spec), robot, ramp_acceleration=8.0)
    assert plan.to_json() == out.read_text()
    assert plan.q.shape == (len(plan), 7)


def test_the_arrays_have_one_row_per_sample_in_si_units(frame_plan):
    n = len(frame_plan)
    assert frame_plan.joints == 3 and frame_plan.method == "optimal"
    for name in ["q", "qd", "qdd", "tau"]:
        a = getattr(frame_plan, name)
        assert a.dtype == np.float64 and a.shape == (n, 3), name
    for name in ["t", "s", "rx", "rv", "ra"]:
        assert getattr(frame_plan, name).shape == (n,), name
    assert np.allclose(np.diff(frame_plan.t), frame_plan.dt)
    # constant hand speed on the path: ds/dt is the plan's speed there
    on_path = np.array(frame_plan.phase) == "path"
    v = np.diff(frame_plan.s)[on_path[1:] & on_path[:-1]] / frame_plan.dt
    assert np.allclose(v, frame_plan.hand_speed, rtol=1e-9)
    # Rx = q1 + q2 + q3 on the Table I arm (Sigma = [1, 1, 1])
    assert np.allclose(frame_plan.q.sum(axis=1), frame_plan.rx)


def test_the_arrays_are_made_once_and_read_only(frame_plan):
    # a loop over plan.q[k] copies nothing: every access is the same array
    assert frame_plan.q is frame_plan.q and frame_plan.t is frame_plan.t
    with pytest.raises(ValueError):
        frame_plan.tau[0, 0] = 1.0


def test_the_binding_limit_is_a_torque_at_its_planning_bound(frame_plan):
    limit, joint, ratio = frame_plan.binding
    assert limit == "torque" and joint in {1, 2, 3}
    assert ratio == pytest.approx(max(frame_plan.planned_check["interval_torque_ratio"]))
    # between the samples the check allows the intervals 0.1 % over the bound (tol::INTERVAL)
    assert 0.99 < ratio <= 1.001


def test_the_check_at_planning_and_again_agree_and_bind_a_joint(frame_plan):
    planned = frame_plan.planned_check
    again = frame_plan.check()
    assert planned == again
    assert max(again["torque_ratio"]) > 0.99 and max(again["torque_ratio"]) <= 1.0 + 1e-9
    assert again["tau_error"] < 1e-8


def test_a_plan_round_trips_through_its_file(frame_plan, tmp_path):
    file = tmp_path / "plan.json"
    frame_plan.save(file)
    back = rp.Plan.load(file)
    assert back.to_json() == frame_plan.to_json()
    assert np.array_equal(back.tau, frame_plan.tau) and back.phase == frame_plan.phase
    assert back.planned_check is None
    assert back.check()["tau_error"] < 1e-8


def test_progress_reports_every_speed_tried():
    # ra0 (the paper's schedule: from 0.15 m/s up by 0.01, then bisection) on the default path
    events = []
    path = rp.Path.from_file("paths/frame.json")
    plan = rp.plan(path, method="ra0", progress=lambda e, v: events.append((e, v)))
    assert plan.to_json() == rp.plan(path, method="ra0").to_json()
    assert events[0] == ("trying", pytest.approx(0.15))
    # the speed planned is the fastest found (ra0's last probe may be a faster one that failed)
    found = [v for e, v in events if e == "found"]
    assert max(found) == pytest.approx(plan.hand_speed, abs=1e-12)
    assert {e for e, _ in events} == {"trying", "found", "failed"}


def test_a_path_from_pieces_is_the_json_spec_it_draws():
    # the frame's first corner drawn as pieces: 6 mm, a 5 mm arc through 90 degrees, 6 mm
    pieces = [
        ("line", (0.25, -0.03), (0.256, -0.03)),
        ("arc", (0.256, -0.03), (0.261, -0.025), (0.256, -0.025), True),
        ("line", (0.261, -0.025), (0.261, -0.019)),
    ]
    path = rp.Path.from_pieces(pieces, name="corner")
    assert path.name == "corner" and path.model == Path("models/arm3.xml")
    assert path.length == pytest.approx(0.012 + 0.005 * np.pi / 2, rel=1e-9)
    # loose pieces are refused by the drawing's rules, malformed ones by their index
    with pytest.raises(rp.PathError):
        rp.Path.from_pieces([pieces[0], pieces[2]])
    with pytest.raises(rp.PathError, match="piece 1") as e:
        rp.Path.from_pieces([pieces[0], ("spline", (0, 0))])
    assert (e.value.kind, e.value.piece) == ("Piece", 1)
    # a square corner needs the fillet, as a drawing's does
    square = [("line", (0.25, -0.03), (0.26, -0.03)), ("line", (0.26, -0.03), (0.26, -0.02))]
    with pytest.raises(rp.PathError):
        rp.Path.from_pieces(square)
    rounded = rp.Path.from_pieces(square, fillet=0.002)
    assert rounded.length < 0.02
    # the model and the work frame as a JSON spec's fields: the iiwa plans the corner
    iiwa = rp.Path.from_pieces(pieces, model=Path("models/iiwa14.xml"),
                               frame=((0.55, 0.0, 0.25), (0.0, 0.0, 0.0)))
    assert iiwa.model == Path("models/iiwa14.xml")
