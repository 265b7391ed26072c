"""vam.plan reaches what `vam plan` does, with the same names: max_memory, along, the motor
angles under the parallelogram drive; and a plan dict carries its model, so that
vam.trajectory(plan) times it on the mechanism it was planned for."""

import json

import numpy as np
import pytest

import vam
from conftest import needs_planner, run_cli

pytestmark = needs_planner

PARALLELOGRAM = {"drive": "parallelogram"}
ALONG = [(4.6, 2.6, 12.0), (5.2, 3.0, 18.0), (5.5, 2.7, 22.0)]


def test_max_memory_is_the_budget_and_is_checked():
    plan = vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), iterations=300, max_memory=50)
    assert plan["status"] == "solved"
    assert plan["max_memory_mb"] == 50
    assert plan["planner_memory_mb"] <= 50
    assert vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), iterations=300)["max_memory_mb"] == 160
    for bad in (0.5, -1, float("nan")):
        with pytest.raises(ValueError, match="max_memory"):
            vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), iterations=300, max_memory=bad)


def test_along_schedules_the_given_poses_as_the_cli_does(cli, tmp_path):
    ours = vam.plan(along=ALONG)
    assert ours["status"] == "solved" and ours["planner"] == "schedule"
    # Every given pose is on the path, in order (a switch repeats a pose).
    poses = [(w["x"], w["y"], w["phi_deg"]) for w in ours["waypoints"]]
    distinct = [p for i, p in enumerate(poses) if i == 0 or p != poses[i - 1]]
    np.testing.assert_allclose(np.array(distinct), np.array(ALONG), rtol=0, atol=1e-12)
    (tmp_path / "along.csv").write_text("x,y,phi_deg\n" + "".join(f"{x},{y},{p}\n" for x, y, p in ALONG))
    p = run_cli(cli, ["plan", "--along", "along.csv", "--out", "plan.json"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    theirs = json.loads((tmp_path / "plan.json").read_text())
    assert ours["waypoints"] == theirs["waypoints"]
    assert ours["cost"] == theirs["cost"]
    with pytest.raises(ValueError, match="along"):
        vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), along=ALONG)
    with pytest.raises(ValueError, match="along"):
        vam.plan(along=[(4.6, 2.6, 12)])
    with pytest.raises(ValueError, match=r"along\[1\]"):
        vam.plan(along=[(4.6, 2.6, 12), (5.0, "a", 1)])


def test_motor_angles_under_the_parallelogram_drive_match_the_cli(cli, tmp_path):
    plan = vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), geometry=PARALLELOGRAM, iterations=400,
                    trajectory={"dt": 0.05})
    tr = plan["trajectory"]
    # The motor angle is theta, the absolute direction of B_iC_i that the parallelogram turns.
    np.testing.assert_array_equal(tr["motor"], tr["theta"])
    (tmp_path / "g.json").write_text(json.dumps(PARALLELOGRAM))
    p = run_cli(cli, ["plan", "--start", "4.6,2.6,12", "--goal", "5.5,2.7,22", "--geometry", "g.json",
                      "--iterations", "400", "--dt", "0.05", "--trajectory", "t.csv"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    lines = (tmp_path / "t.csv").read_text().splitlines()
    header = lines[0].split(",")
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])  # every field a number
    motor = rows[:, [header.index(f"motor{i}") for i in (1, 2, 3)]]
    np.testing.assert_allclose(tr["motor"], motor, rtol=0, atol=1e-9)
    # The relative drive has no motor columns, in the CSV nor here.
    assert "motor" not in vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), iterations=400, trajectory=True)["trajectory"]


def test_the_plan_carries_its_geometry_scene_and_thresholds():
    scene = {"obstacles": [{"circle": {"center": [9.0, 7.0], "radius": 0.2}}]}
    plan = vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), geometry=PARALLELOGRAM, scene=scene, iterations=400,
                    max_psi=72, min_inv_kappa=0.14)
    assert plan["geometry"] == vam.Mechanism(PARALLELOGRAM).geometry
    assert plan["geometry"]["drive"] == "parallelogram"
    assert plan["scene"]["obstacles"][0]["circle"]["radius"] == 0.2
    assert plan["settings"] == {"index": "J", "length": 0.0, "min_inv_kappa": 0.14, "max_psi": 72}
    assert vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), iterations=300)["scene"] is None
    # The dict survives JSON (as a user would save it) and still times on its own model.
    again = json.loads(json.dumps(plan))
    for p in (plan, again):
        tr = vam.trajectory(p, dt=0.05)
        assert tr["duration_s"] > 0 and "motor" in tr  # the parallelogram drive, from the plan
        assert tr["max_psi_deg"] < 72


def test_a_different_geometry_or_scene_is_named_not_a_validity_failure():
    plan = vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), geometry=PARALLELOGRAM, iterations=400)
    with pytest.raises(ValueError, match="geometry.*differs from the geometry the plan was made for"):
        vam.trajectory(plan, geometry={"drive": "relative"})
    with pytest.raises(ValueError, match="differs"):
        vam.trajectory(plan, geometry={"distal_lengths": [3.1, 3.1, 3.1], "drive": "parallelogram"})
    # The same geometry, given again, is fine.
    assert vam.trajectory(plan, geometry=PARALLELOGRAM, dt=0.05)["duration_s"] > 0
    scene = {"obstacles": [{"circle": {"center": [9.0, 7.0], "radius": 0.2}}]}
    with pytest.raises(ValueError, match="scene.*differs from the scene the plan was made in"):
        vam.trajectory(plan, scene=scene)
    # A bare list of waypoints records nothing: the given geometry is taken as it is.
    tr = vam.trajectory(plan["waypoints"], geometry=PARALLELOGRAM, dt=0.05)
    assert "motor" in tr
