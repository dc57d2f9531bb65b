"""Each failure raises its own exception type, with the Rust error's fields; a raise in the
progress callback (Ctrl-C among them) stops planning at once."""

import json
import os
import pickle
import signal
import threading
import time

import pytest

import redundant_plan as rp


def test_a_malformed_path_names_its_segment(tmp_path):
    spec = {"name": "bad", "start": [0.25, 0.0], "heading_deg": 0.0, "segments": [{"line": 0.01}, {"arc": {"radius": -1, "angle_deg": 90}}]}
    file = tmp_path / "bad.json"
    file.write_text(json.dumps(spec))
    with pytest.raises(rp.PathError) as e:
        rp.Path.from_file(file)
    assert e.value.kind == "PathSegment" and e.value.segment == 2


def test_a_path_out_of_reach_names_where(tmp_path):
    path = rp.Path.from_json(json.dumps({"name": "far", "start": [2.0, 0.0], "heading_deg": 0.0, "segments": [{"line": 0.01}]}))
    with pytest.raises(rp.PathError) as e:
        rp.plan(path)
    assert e.value.kind == "Unreachable" and e.value.point[0] == pytest.approx(2.0)


def test_a_bad_model_is_a_model_error(tmp_path):
    file = tmp_path / "arm.xml"
    file.write_text("<mujoco><worldbody><body></mujoco>")
    with pytest.raises(rp.ModelError) as e:
        rp.Robot.from_file(file)
    assert e.value.kind in {"ModelLoad", "ModelXml"}
    with pytest.raises(rp.ModelError):
        rp.Robot.from_file(tmp_path / "missing.xml")


def tight_corner():
    """A 1 mm corner of the Table I arm (2 mm leads, a 0.5 mm arc through 90 degrees)."""
    spec = {"name": "tight", "start": [0.25, -0.002], "heading_deg": 0.0,
            "segments": [{"line": 0.002}, {"arc": {"radius": 0.0005, "angle_deg": 90}}, {"line": 0.002}]}
    return rp.Path.from_json(json.dumps(spec))


@pytest.fixture(scope="module")
def infeasible():
    """The error of planning the tight corner at 99 % margin: nothing moves along it within 1 %
    of the torque limits."""
    with pytest.raises(rp.InfeasibleError) as e:
        rp.plan(tight_corner(), margin=0.99)
    return e.value


def test_an_infeasible_speed_says_where_and_what_bound(infeasible):
    err = infeasible
    assert err.kind == "Infeasible" and err.speed < 0.01
    assert -0.5 < err.s < 0.5 and err.stop
    # optimal's empty viable set names no limit (the paper's methods name the torque bound where
    # one binds: tests/suite/diagnostics.rs)
    assert "viable set" in err.stop
    assert err.limit is None and err.joints == [] and err.lower_joint is None


def test_an_error_survives_pickling(infeasible):
    back = pickle.loads(pickle.dumps(infeasible))
    assert type(back) is rp.InfeasibleError and str(back) == str(infeasible)
    assert (back.kind, back.speed, back.s, back.fields) == (
        infeasible.kind, infeasible.speed, infeasible.s, infeasible.fields)


def test_a_file_that_is_not_json_is_an_input_error():
    with pytest.raises(rp.InputError) as e:
        rp.Path.from_json("{ not json")
    assert e.value.kind == "Json"


def test_a_setting_out_of_range_is_named():
    with pytest.raises(rp.SettingError) as e:
        rp.plan(rp.Path.from_file("paths/frame.json"), bins=0)
    assert e.value.name == "bins"
    with pytest.raises(rp.SettingError) as e:
        rp.plan(rp.Path.from_file("paths/frame.json"), method="fastest")
    assert (e.value.name, e.value.value) == ("method", "fastest") and "optimal" in e.value.reason


def test_an_edited_plan_is_refused(frame_plan, tmp_path):
    text = frame_plan.to_json().replace('"method":"optimal"', '"method":"ra0"', 1)
    assert text != frame_plan.to_json()
    file = tmp_path / "edited.json"
    file.write_text(text)
    with pytest.raises(rp.PlanFileError):
        rp.Plan.load(file)


def test_a_plan_is_not_saved_over_a_folder(frame_plan, tmp_path):
    (tmp_path / "plan.json").mkdir()
    with pytest.raises(rp.FileError):
        frame_plan.save(tmp_path / "plan.json")


def test_a_raise_in_the_progress_callback_is_raised_from_the_call():
    class Stop(Exception):
        pass

    def stop(event, speed):
        raise Stop(event)

    with pytest.raises(Stop, match="trying"):
        rp.plan(rp.Path.from_file("paths/frame.json"), progress=stop)


def test_ctrl_c_stops_planning_after_the_speed_it_came_in():
    # the UR5e's path takes about a minute to plan in the test build, its first speed a few
    # seconds: a SIGINT from another thread while the planner runs (no callback: the planner's
    # own look for a signal at the next speed raises it) stops the search there
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    # Python's own SIGINT handler, whatever the test runner inherited (a background job's shell
    # ignores SIGINT, and Python then installs no handler)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    t0 = time.monotonic()
    try:
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            rp.plan(rp.Path.from_file("paths/ur5e_frame.json"))
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    # not the whole search (a generous bound: one or two speeds' work, not a race)
    assert time.monotonic() - t0 < 30
