"""Each failure raises its own exception type, with the Rust error's fields; a raise in the
progress callback (Ctrl-C among them) stops planning at once."""

import json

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


def test_an_infeasible_speed_says_where_and_what_bound():
    # a 1 mm corner at 99 % margin: nothing moves along it within 1 % of the torque limits
    spec = {"name": "tight", "start": [0.25, -0.002], "heading_deg": 0.0,
            "segments": [{"line": 0.002}, {"arc": {"radius": 0.0005, "angle_deg": 90}}, {"line": 0.002}]}
    with pytest.raises(rp.InfeasibleError) as e:
        rp.plan(rp.Path.from_json(json.dumps(spec)), margin=0.99)
    err = e.value
    assert err.kind == "Infeasible" and err.speed < 0.01 and isinstance(err.stop, str)
    assert err.limit in {None, "torque", "velocity", "workspace"}


def test_a_file_that_is_not_json_is_an_input_error():
    with pytest.raises(rp.InputError) as e:
        rp.Path.from_json("{ not json")
    assert e.value.kind == "Json"


def test_a_setting_out_of_range_is_named():
    with pytest.raises(rp.SettingError) as e:
        rp.plan(rp.Path.from_file("paths/frame.json"), bins=0)
    assert e.value.name == "bins"
    with pytest.raises(ValueError):
        rp.plan(rp.Path.from_file("paths/frame.json"), method="fastest")


def test_an_edited_plan_is_refused(tmp_path):
    plan = rp.plan(rp.Path.from_file("paths/frame.json"), method="ra0")
    text = plan.to_json().replace('"method":"ra0"', '"method":"optimal"', 1)
    assert text != plan.to_json()
    file = tmp_path / "edited.json"
    file.write_text(text)
    with pytest.raises(rp.PlanFileError):
        rp.Plan.load(file)


def test_a_plan_is_not_saved_over_a_folder(tmp_path):
    plan = rp.plan(rp.Path.from_file("paths/frame.json"), method="ra0")
    (tmp_path / "plan.json").mkdir()
    with pytest.raises(rp.OutputError):
        plan.save(tmp_path / "plan.json")


def test_a_raise_in_the_progress_callback_stops_planning():
    seen = []

    def stop(event, speed):
        seen.append(event)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rp.plan(rp.Path.from_file("paths/frame.json"), progress=stop)
    # stopped at the first speed's report: nothing was tried after it
    assert seen == ["trying"]
