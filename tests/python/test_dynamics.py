"""Mechanism.inverse_dynamics against the trajectory's own torques, and its errors."""

import numpy as np
import pytest

import vam

GEOMETRY = {"dynamics": {"length_unit_m": 0.05, "proximal": {"mass": 0.25}, "distal": {"mass": 0.2},
                         "platform": {"mass": 0.5}, "rotor_inertia": 4.5e-4, "gravity": [0.0, -9.81]}}


def test_inverse_dynamics_reproduces_the_trajectory_torques():
    plan = vam.plan(geometry=GEOMETRY, iterations=500, seed=3,
                    trajectory={"max_joint_velocity": 200.0, "max_joint_acceleration": 2000.0, "payload": (0.5, -1.0, 0.02)})
    tr = plan["trajectory"]
    assert np.abs(tr["torque"]).max() > 0
    mech = vam.Mechanism(GEOMETRY)
    for mode in np.unique(tr["mode"]):
        k = tr["mode"] == mode
        r = mech.inverse_dynamics(tr["x"][k], tr["y"][k], tr["phi_deg"][k], *tr["velocity"][k].T,
                                  *tr["acceleration"][k].T, mode=int(mode), payload=(0.5, -1.0, 0.02))
        assert (r["status"] == "ok").all()
        np.testing.assert_allclose(r["torque"], tr["torque"][k], rtol=1e-9, atol=1e-12)


def test_inverse_dynamics_broadcasts_and_reports_unreachable_poses():
    mech = vam.Mechanism(GEOMETRY)
    r = mech.inverse_dynamics([5.0, 100.0], 2.9, 10.0, 0, 0, 0, 0, 0, 0, mode=1)
    assert r["torque"].shape == (2, 3)
    assert list(r["status"]) == ["ok", "unreachable"]
    assert (r["torque"][1] == 0).all() and np.isfinite(r["torque"]).all()
    with pytest.raises(Exception, match="mode"):
        mech.inverse_dynamics(5, 2.9, 10, 0, 0, 0, 0, 0, 0, mode=9)
    with pytest.raises(Exception, match="xd"):
        mech.inverse_dynamics(5, 2.9, 10, float("nan"), 0, 0, 0, 0, 0, mode=1)
