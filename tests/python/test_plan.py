"""vam.plan and vam.trajectory: plan.json's fields, determinism, and a path that holds."""

import json
import math

import numpy as np
import pytest

import vam
from conftest import needs_planner, run_cli

pytestmark = needs_planner

RHO = 5 / math.sqrt(3)


def motion_samples(a, b, step):
    """Poses along a motion (straight line in x, y; shortest arc in phi), both ends included."""
    dphi = (b["phi_deg"] - a["phi_deg"] + 180.0) % 360.0 - 180.0
    length = math.hypot(math.hypot(b["x"] - a["x"], b["y"] - a["y"]), RHO * math.radians(dphi))
    t = np.linspace(0.0, 1.0, max(2, int(math.ceil(length / step)) + 1))
    return a["x"] + t * (b["x"] - a["x"]), a["y"] + t * (b["y"] - a["y"]), a["phi_deg"] + t * dphi


def assert_path_valid(plan, mech=None, step=0.004, scene=None):
    """Re-validates a plan with Mechanism.indices: every motion sampled, switches at one pose."""
    mech = mech or vam.Mechanism()
    w = plan["waypoints"]
    assert len(w) >= 2
    switches = 0
    for a, b in zip(w, w[1:]):
        if a["mode"] != b["mode"]:
            switches += 1
            assert (a["x"], a["y"], a["phi_deg"]) == (b["x"], b["y"], b["phi_deg"])
            both = mech.indices(a["x"], a["y"], a["phi_deg"], scene=scene)["valid"]
            assert both[a["mode"] - 1] and both[b["mode"] - 1]
            continue
        x, y, phi = motion_samples(a, b, step)
        assert mech.indices(x, y, phi, mode=a["mode"], scene=scene)["valid"].all()
    assert switches == plan["switches"]


def test_the_demonstration_query_needs_a_switch_and_holds():
    start, goal = vam.demonstration_query()
    plan = vam.plan(iterations=800, seed=2)
    assert plan["status"] == "solved"
    assert plan["switches"] >= 1 and plan["clutch_changes"] >= plan["switches"]
    w = plan["waypoints"]
    assert (w[0]["x"], w[0]["y"], w[0]["phi_deg"]) == pytest.approx(start, abs=1e-12)
    assert (w[-1]["x"], w[-1]["y"], w[-1]["phi_deg"]) == pytest.approx(goal, abs=1e-12)
    assert plan["cost"] == pytest.approx(plan["length"] + 1.0 * plan["switches"], rel=1e-12)
    assert plan["min_inv_kappa"]["value"] > 0.15 and plan["max_psi_deg"]["value"] < 75
    assert_path_valid(plan)


def test_iterations_make_the_plan_deterministic_and_equal_to_the_cli(cli, tmp_path):
    args = dict(iterations=600, seed=5, switch_cost=0.5)
    ours = vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), **args)
    again = vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), **args)
    p = run_cli(cli, ["plan", "--start", "4.6,2.6,12", "--goal", "5.5,2.7,22", "--iterations", "600", "--seed", "5",
                      "--switch-cost", "0.5", "--out", "plan.json"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    theirs = json.loads((tmp_path / "plan.json").read_text())
    timings = ("planning_time_s", "time_to_first_s")
    # The dict also records the model it was planned on (test_parity.py checks those).
    model = ("geometry", "scene", "settings")
    strip = lambda d: {k: v for k, v in d.items() if k not in timings + model}
    assert strip(ours) == strip(again) == strip(theirs)
    assert set(ours) == set(theirs) | set(model)
    assert_path_valid(ours)


def test_geometry_and_thresholds_reach_the_planner():
    geometry = {"distal_lengths": [3.1, 3.1, 3.1]}
    mech = vam.Mechanism(geometry)
    start = (4.6, 2.6, 12)
    assert mech.indices(*start)["valid"].any()
    plan = vam.plan(start, (5.5, 2.7, 22), geometry=geometry, iterations=400, max_psi=70, index="A")
    assert plan["status"] == "solved"
    assert plan["max_psi_deg"]["value"] < 70
    w = plan["waypoints"]
    for a, b in zip(w, w[1:]):
        if a["mode"] == b["mode"]:
            x, y, phi = motion_samples(a, b, 0.004)
            r = mech.indices(x, y, phi, mode=a["mode"], index="A", max_psi=70)
            assert r["valid"].all()


def test_no_path_is_a_status_not_an_exception():
    # With psi < 25 deg these two orientations lie in separate valid regions.
    plan = vam.plan((5, 2.9, 0), (5, 2.9, -60), max_psi=25, iterations=3000)
    assert plan["status"] == "no_path"
    assert "waypoints" not in plan and plan["cost"] is None and plan["switches"] is None
    assert "3000 iterations" in plan["reason"]
    with pytest.raises(ValueError, match="no_path"):
        vam.trajectory(plan)
    assert "trajectory" not in vam.plan((5, 2.9, 0), (5, 2.9, -60), max_psi=25, iterations=300, trajectory=True)


def test_the_trajectory_stops_only_at_switches_and_matches_the_cli(cli, tmp_path):
    plan = vam.plan(iterations=500, seed=3, trajectory={"dt": 0.02, "switch_duration": 0.25})
    tr = plan["trajectory"]
    assert tr["limits"]["dt_s"] == 0.02 and tr["limits"]["switch_duration_s"] == 0.25
    n = tr["samples"]
    assert tr["t"].shape == (n,) and tr["q"].shape == (n, 3) and tr["mode"].shape == (n,)
    assert np.all(np.diff(tr["t"]) >= 0) and tr["t"][-1] == pytest.approx(tr["duration_s"])
    assert len(tr["switch_events"]) == plan["switches"]
    for e in tr["switch_events"]:
        held = (tr["t"] >= e["t_start_s"]) & (tr["t"] <= e["t_end_s"])
        assert held.sum() >= 2
        np.testing.assert_array_equal(tr["x"][held], e["x"])
    # The same timing from the plan dict, and the CLI's CSV for the same plan.
    again = vam.trajectory(plan, dt=0.02, switch_duration=0.25)
    np.testing.assert_array_equal(again["q"], tr["q"])
    p = run_cli(cli, ["plan", "--iterations", "500", "--seed", "3", "--dt", "0.02", "--switch-duration", "0.25",
                      "--trajectory", "t.csv", "--out", "plan.json", "--svg", "plan.svg"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    # Every field is a number (drive1..3 too: 1 or 2), so the file loads as a matrix.
    csv = np.loadtxt(tmp_path / "t.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(csv[:, 0], tr["t"])
    np.testing.assert_array_equal(csv[:, 4], tr["mode"])
    np.testing.assert_array_equal(csv[:, 5:8], tr["q"])
    # The platform's rates follow the older columns (no motor or torque columns here).
    np.testing.assert_array_equal(csv[:, 14:17], tr["velocity"])
    np.testing.assert_array_equal(csv[:, 17:20], tr["acceleration"])
    assert np.abs(tr["velocity"]).max() > 0
    summary = json.loads((tmp_path / "plan.json").read_text())["trajectory"]
    assert summary == {k: tr[k] for k in summary}


def test_planning_releases_the_gil():
    import threading
    import time

    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        vam.plan(time=0.3, planner="RRTstar")  # anytime: runs the whole budget
    finally:
        stop.set()
        t.join()
    assert len(ticks) > 20


def test_schedule_by_time_is_never_slower_than_the_default():
    plan = vam.plan(iterations=500, seed=3, trajectory={"switch_duration": 0.05}, schedule="time")
    assert plan["status"] == "solved"
    s = plan["schedule"]
    assert s["criterion"] == "time"
    assert s["duration_s"] <= s["default_duration_s"]
    assert plan["trajectory"]["duration_s"] == pytest.approx(s["duration_s"])
    with pytest.raises(vam.Error if hasattr(vam, "Error") else Exception, match="schedule"):
        vam.plan(iterations=10, schedule="fastest")


def test_a_lattice_plan_records_its_spacing_and_no_other_plan_does():
    query = ((4.6, 2.6, 12), (5.5, 2.7, 22))
    given = vam.plan(*query, planner="lattice", time=30,
                     planner_params={"xy_resolution": 0.25, "phi_resolution_deg": 5})
    assert given["status"] == "solved"
    assert given["lattice"] == {"xy_resolution": 0.25, "phi_resolution_deg": 5}
    # Coarse to fine from the default 0.05 / 1 deg: the level that produced the path.
    default = vam.plan(*query, planner="lattice", time=2)
    spacing = default["lattice"]
    assert any(spacing["xy_resolution"] == pytest.approx(0.05 * f) for f in (1, 2, 4))
    assert spacing["phi_resolution_deg"] == pytest.approx(20 * spacing["xy_resolution"])
    assert "lattice" not in vam.plan(*query, iterations=300)
    assert "lattice" not in vam.plan(along=[query[0], (5.0, 2.65, 17), query[1]])
