"""Every error path: ValueError with the CLI's message for invalid input, never a crash."""

import json
import math

import numpy as np
import pytest

import vam
from conftest import cli_message, needs_planner, run_cli

BAD_GEOMETRIES = [
    {"foo": 1},
    {"distal_lengths": [3, -1, 3]},
    {"proximal_lengths": [3, 3]},
    {"base_points": [[0, 0], [1, 1], [2, 2]]},
    {"platform_points": [[0, 0], [1, 0], [0, 1]]},
    {"working_mode": "++"},
    {"drive": "belt"},
    {"distal_lengths": "long"},
]


@pytest.mark.parametrize("geometry", BAD_GEOMETRIES, ids=lambda g: next(iter(g)))
def test_bad_geometry_files_raise_the_cli_message(cli, tmp_path, geometry):
    path = tmp_path / "geometry.json"
    path.write_text(json.dumps(geometry))
    expected = cli_message(run_cli(cli, ["indices", "--geometry", str(path)], stdin="x,y,phi_deg,mode\n"))
    with pytest.raises(ValueError) as error:
        vam.Mechanism(path)
    assert str(error.value) == expected
    # The dict form names the same field under "geometry" instead of the file name.
    with pytest.raises(ValueError) as error:
        vam.Mechanism(geometry)
    assert str(error.value) == expected.replace(str(path), "geometry", 1)


def test_unreadable_geometry_files_raise_the_cli_message(cli, tmp_path):
    (tmp_path / "malformed.json").write_text('{"drive": ')
    for name in ("missing.json", "malformed.json", "."):
        path = str(tmp_path / name)
        process = run_cli(cli, ["indices", "--geometry", path], stdin="x,y,phi_deg,mode\n")
        assert process.returncode in (1, 3)
        expected = process.stderr.strip().split(": ", 2)[2]  # after "vam: <kind>: "
        with pytest.raises(ValueError) as error:
            vam.Mechanism(path)
        assert str(error.value) == expected


@pytest.mark.parametrize("geometry,named", [
    (42, "geometry: must be None, a geometry file path or a dict"), ([1, 2], "geometry: must be"),
    ({"drive": object()}, "geometry: cannot be written as JSON: holds <object object"),
    ({"distal_lengths": [3, math.nan, 3]}, "geometry: cannot be written as JSON: Out of range float"),
    ("", "geometry: is an empty path"),
])
def test_geometry_of_the_wrong_kind(geometry, named):
    with pytest.raises(ValueError, match=f"^{named}"):
        vam.Mechanism(geometry)


def test_numpy_values_in_a_geometry_dict_are_accepted():
    mech = vam.Mechanism({"distal_lengths": np.array([3.2, 3.2, 3.2]), "proximal_lengths": [np.float64(3)] * 3})
    assert mech.geometry["distal_lengths"] == [3.2, 3.2, 3.2]


@pytest.mark.parametrize("call,message", [
    (lambda m: m.indices(np.nan, 1, 1), r"^x: must be a finite number, got nan$"),
    (lambda m: m.indices([[1, 2], [3, 4]], 1, [[0, 0], [0, np.inf]]), r"^phi_deg\[1, 1\]: must be a finite number, got inf$"),
    (lambda m: m.indices([1, 2], [1, 2, 3], 0), r"^x, y, phi_deg: shapes do not broadcast.*x \(2,\), y \(3,\)"),
    (lambda m: m.indices("a", 1, 1), r"^x: must be a number or an array of numbers"),
    (lambda m: m.indices(1, 1, 1, mode=9), r"^mode: must be 1 to 8, or 0 for all eight, got 9$"),
    (lambda m: m.indices(1, 1, 1, mode=-1), r"^mode: "),
    (lambda m: m.indices(1, 1, 1, index="K"), r'^index: must be J .* got "K"$'),
    (lambda m: m.indices(1, 1, 1, length=-2), r"^length: must be positive \(or 0 for the default\), got -2$"),
    (lambda m: m.indices(1, 1, 1, length=math.inf), r"^length: "),
    (lambda m: m.indices(1, 1, 1, min_inv_kappa=1.5), r"^min_inv_kappa: must lie in \[0, 1\), got 1.5$"),
    (lambda m: m.indices(1, 1, 1, max_psi=0), r"^max_psi: must lie in \(0, 90\] degrees, got 0$"),
    (lambda m: m.indices(1, 1, 1, threads=-1), r"^threads: "),
    (lambda m: m.indices(1, 1, 1, scene=[]), r"^scene: must be None, a scene file path or a dict"),
    (lambda m: m.workspace_tables(grid=5), r"grid"),
    (lambda m: m.workspace_tables(grid=50, phi_step_deg=0), r"step"),
    (lambda m: m.workspace_tables(grid=50, table="4"), r"^table: "),
    (lambda m: m.workspace_tables(grid=50, phi_deg=math.nan), r"^phi_deg: "),
    (lambda m: m.workspace_tables(grid=50, threads=0), r"threads"),
])
def test_bad_arguments_raise_value_error_naming_them(call, message):
    with pytest.raises(ValueError, match=message):
        call(vam.Mechanism())


@needs_planner
def test_bad_endpoints_raise_the_cli_message(cli, tmp_path):
    cases = [("5,2.9,10", "9.5,0.3,10"), ("5,2.9,10", "0,0,0"), ("5,2.9,10", "5,2.9,80")]
    for start, goal in cases:
        expected = cli_message(run_cli(cli, ["plan", "--start", start, "--goal", goal, "--out", "p.json"], cwd=tmp_path))
        with pytest.raises(ValueError) as error:
            vam.plan([float(v) for v in start.split(",")], [float(v) for v in goal.split(",")], iterations=10)
        assert str(error.value) == expected
    assert not (tmp_path / "p.json").exists()


@needs_planner
@pytest.mark.parametrize("kwargs,message", [
    ({"start": (5, 2.9, 10)}, r"^goal: start and goal go together"),
    ({"goal": (5, 2.9, 10)}, r"^start: "),
    ({"start": (5, 2.9), "goal": (5, 2.9, 0)}, r"^start: expected x, y, phi_deg: three numbers"),
    ({"start": "5,2.9,0", "goal": (5, 2.9, 0)}, r"^start: expected"),
    ({"start": (5, "a", 0), "goal": (5, 2.9, 0)}, r"^start\[1\]: must be a number"),
    ({"start": ("5", 2.9, 0), "goal": (5, 2.9, 0)}, r'^start\[0\]: must be a number, got "5"$'),
    ({"start": (5, 2.9, math.nan), "goal": (5, 2.9, 0)}, r"^start\[2\]: must be a finite number, got nan$"),
    ({"time": 0}, r"^time: must be above 0 s, got 0$"),
    ({"time": math.nan}, r"^time: "),
    ({"iterations": -1}, r"^iterations: below the bound 0, got -1$"),
    ({"iterations": 2.5}, r"^iterations: must be a whole number, got 2.5$"),
    ({"switch_cost": 2e6}, r"^switch_cost: above the bound 1000000 \(a switch costing more.*, got 2e\+06$"),
    ({"seed": 0}, r"^seed: "),
    ({"seed": 2**32}, r"^seed: "),
    ({"switch_cost": -1}, r"^switch_cost: below the bound 0, got -1$"),
    ({"modes": [1, 9]}, r"^modes: must be actuating modes 1-8"),
    ({"rate": 10, "dt": 0.1}, r"^dt: excludes rate"),
    ({"roadmap": "r.rm"}, r"^roadmap: unknown key"),
    ({"planner": "astar"}, r'^planner: unknown planner "astar"; known: vamrm'),
    ({"objective": "speed"}, r'^objective: unknown objective "speed"'),
    ({"start_mode": 9}, r"^start_mode: above the bound 8 \(actuating modes are 1 to 8\), got 9$"),
    ({"goal_mode": 1}, r"^goal: .*mode 1"),
    ({"geometry": {"bad": 1}}, r"^geometry.bad: unknown key"),
    ({"scene": "missing-scene.json"}, r"^missing-scene.json: cannot be read"),
    ({"min_inv_kappa": -0.1}, r"^min_inv_kappa: "),
    ({"trajectory": "yes"}, r"^trajectory: must be False, True or a dict"),
    ({"trajectory": {"dt": 0}}, r"^dt: "),
    ({"trajectory": {"max_joint_velocity": -1}}, r"^max_joint_velocity: "),
    ({"trajectory": {"speed": 1}}, r"^speed: unknown trajectory option"),
    ({"trajectory": {"payload": (1, 2)}}, r"^payload: expected fx, fy, mz: three numbers"),
])
def test_bad_plan_arguments_raise_value_error_naming_them(kwargs, message):
    kwargs.setdefault("iterations", 10)
    with pytest.raises(ValueError, match=message):
        vam.plan(**kwargs)


@needs_planner
@pytest.mark.parametrize("plan,message", [
    ({"status": "no_path", "cost": None}, r"^plan: has no path to time \(status no_path\)$"),
    ({"status": "solved"}, r'^plan: has no "waypoints"$'),
    ([], r"^plan: has no waypoints$"),
    ([{"x": 5, "y": 2.9, "phi_deg": 10}], r'^plan.waypoints\[0\]: has no "mode"$'),
    ([{"x": 5, "y": 2.9, "phi_deg": 10, "mode": 9}], r"^plan.waypoints\[0\].mode: actuating mode must be 1 to 8"),
    ([{"x": 5, "y": 2.9, "phi_deg": 10, "mode": 2.5}], r"^plan.waypoints\[0\].mode: "),
    ([{"x": 5, "y": math.inf, "phi_deg": 10, "mode": 1}], r"^plan.waypoints\[0\].y: must be a finite number"),
    ([7], r"^plan.waypoints\[0\]: must be a dict"),
    ("plan.json", r"^plan: must be a dict returned by vam.plan"),
])
def test_bad_plans_to_time_raise_value_error(plan, message):
    with pytest.raises(ValueError, match=message):
        vam.trajectory(plan)


@needs_planner
def test_a_pose_the_timing_cannot_reach_is_a_clear_error():
    with pytest.raises(ValueError):
        vam.trajectory([{"x": 0.0, "y": 0.0, "phi_deg": 0.0, "mode": 1}, {"x": 0.1, "y": 0.0, "phi_deg": 0.0, "mode": 1}])


def test_rates_and_planner_parameters_beyond_what_the_model_can_take_are_named():
    from pathlib import Path
    mech = vam.Mechanism(str(Path(__file__).resolve().parents[2] / "examples" / "geometries" / "tabletop.json"))
    x0, y0, x1, y1 = mech.reachable_box()
    pose = ((x0 + x1) / 2, (y0 + y1) / 2, 0.0)
    # A rate whose square overflows used to give NaN torques with status "ok".
    with pytest.raises(ValueError, match=r"xd: magnitude above the bound 1e\+09"):
        mech.inverse_dynamics(*pose, 1e200, 0, 0, 0, 0, 0, mode=1)
    with pytest.raises(ValueError, match=r"payload\[1\]: magnitude above the bound"):
        mech.inverse_dynamics(*pose, 0, 0, 0, 0, 0, 0, mode=1, payload=(0, 1e300, 0))
    r = mech.inverse_dynamics(*pose, 1e9, 0, 0, 0, 0, 0, mode=1)  # at the bound: finite
    assert np.isfinite(r["torque"]).all() or (r["status"] != "ok").all()
    if hasattr(vam, "plan"):
        for value in ("1=2", "0x10", "inf"):
            with pytest.raises(ValueError, match="planner_params.edge_probes: must be a decimal number"):
                vam.plan(iterations=50, planner_params={"edge_probes": value})
