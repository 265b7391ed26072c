"""Limits per joint through Python: max_joint_velocity (and acceleration, jerk) take one
number or three (a tuple, a list or a numpy array), read by the option table's reader as
the program reads its flags; the geometry's actuator_limits are the defaults; the result's
limits show the limits in force per joint; each joint stays within its own limit and the
lowered one binds; bad values raise ValueError naming the option."""

import json
import re

import numpy as np
import pytest

import vam
from conftest import needs_planner, run_cli

pytestmark = needs_planner

START, GOAL = (4.2, 0.25, 10.0), (7.65, 3.6, 10.0)


@pytest.fixture(scope="module")
def plan():
    return vam.plan(START, GOAL, iterations=300, seed=7)


def peak_rates(tr):
    """Largest |dq_i/dt| of each joint between samples of one mode, deg/s."""
    t, q, mode = tr["t"], tr["q"], tr["mode"]
    dt = np.diff(t)
    keep = (np.diff(mode) == 0) & (dt > 1e-6)
    return (np.abs(np.diff(q, axis=0))[keep] / dt[keep, None]).max(axis=0)


def test_three_numbers_in_any_sequence_are_the_same_and_one_number_is_all_three(plan):
    base = vam.trajectory(plan)
    for same in (45, 45.0, (45, 45, 45), [45, 45, 45], np.array([45.0, 45.0, 45.0])):
        np.testing.assert_array_equal(vam.trajectory(plan, max_joint_velocity=same)["q"], base["q"])
    low = [vam.trajectory(plan, max_joint_velocity=v) for v in ((45, 45, 20), [45, 45, 20], np.array([45, 45, 20]))]
    for tr in low[1:]:
        np.testing.assert_array_equal(tr["q"], low[0]["q"])
    assert low[0]["limits"]["max_joint_velocity_deg_s"] == [45.0, 45.0, 20.0]
    assert base["limits"]["max_joint_velocity_deg_s"] == [45.0, 45.0, 45.0]


def test_each_joint_stays_within_its_own_limit_and_the_lowered_one_binds(plan):
    base = vam.trajectory(plan)
    p0 = peak_rates(base)
    for joint in range(3):
        limits = [45.0, 45.0, 45.0]
        limits[joint] = round(0.5 * p0[joint], 3)
        tr = vam.trajectory(plan, max_joint_velocity=limits)
        p = peak_rates(tr)
        assert np.all(p <= np.array(limits) * 1.01), (joint, p, limits)
        assert p[joint] >= 0.95 * limits[joint], (joint, p, limits)  # 97 % of the limit is kept
        assert tr["duration_s"] >= base["duration_s"]


def test_the_geometry_gives_the_defaults_and_the_options_replace_them(plan):
    geometry = dict(vam.Mechanism().geometry, actuator_limits={"max_velocity_deg_s": [45, 25, 45],
                                                               "max_acceleration_deg_s2": 70})
    limited = vam.plan(START, GOAL, iterations=300, seed=7, geometry=geometry, trajectory=True)["trajectory"]
    assert limited["limits"]["max_joint_velocity_deg_s"] == [45.0, 25.0, 45.0]
    assert limited["limits"]["max_joint_acceleration_deg_s2"] == [70.0, 70.0, 70.0]
    assert peak_rates(limited)[1] <= 25.0 * 1.01
    replaced = vam.plan(START, GOAL, iterations=300, seed=7, geometry=geometry,
                        trajectory={"max_joint_velocity": 40})["trajectory"]
    assert replaced["limits"]["max_joint_velocity_deg_s"] == [40.0, 40.0, 40.0]
    assert replaced["limits"]["max_joint_acceleration_deg_s2"] == [70.0, 70.0, 70.0]


@pytest.mark.parametrize("key", ["max_joint_velocity", "max_joint_acceleration", "max_joint_jerk"])
@pytest.mark.parametrize("value, named", [
    ((45, 45), ""), ([45, 45, 45, 45], ""), (-5, ""), (float("nan"), ""), ("fast", ""),
    ((45, -5, 45), "[1]"), ([45, 45, float("nan")], "[2]"), ((45, "x", 45), "[1]"), ([[45], 45, 45], "[0]"),
])
def test_bad_values_raise_value_error_naming_the_option(plan, key, value, named):
    with pytest.raises(ValueError, match="^" + re.escape(key + named) + ": "):
        vam.trajectory(plan, **{key: value})


def test_a_jerk_of_zero_beside_a_limit_is_refused_naming_the_joint(plan):
    with pytest.raises(ValueError, match=r"^max_joint_jerk\[1\]: must be positive when another joint has a limit"):
        vam.trajectory(plan, max_joint_jerk=(500, 0, 500))
    assert vam.trajectory(plan, max_joint_jerk=(0, 0, 0))["limits"]["max_joint_jerk_deg_s3"] is None


def test_python_and_the_program_time_the_same_per_joint_limits_alike(cli, tmp_path):
    p = run_cli(cli, ["plan", "--start", "4.2,0.25,10", "--goal", "7.65,3.6,10", "--iterations", "300", "--seed", "7",
                      "--max-joint-velocity", "45,30,40", "--trajectory", "t.csv", "--out", "p.json"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    tr = vam.plan(START, GOAL, iterations=300, seed=7, trajectory={"max_joint_velocity": (45, 30, 40)})["trajectory"]
    csv = np.loadtxt(tmp_path / "t.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(csv[:, 5:8], tr["q"])
    summary = json.loads((tmp_path / "p.json").read_text())["trajectory"]
    assert summary["limits"] == tr["limits"]
