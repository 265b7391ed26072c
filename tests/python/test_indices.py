"""Mechanism.indices against the `vam indices` program and its own properties."""

import json

import numpy as np
import pytest

import vam
from conftest import random_poses, run_cli

KEYS = ("reachable", "inv_kappa", "psi_deg", "valid")


def cli_indices(cli, x, y, phi, mode, options=()):
    """The CLI's rows as arrays of shape (n, modes)."""
    rows = "".join(f"{a!r},{b!r},{c!r},{mode}\n" for a, b, c in zip(x.tolist(), y.tolist(), phi.tolist()))
    p = run_cli(cli, ["indices", *options], stdin="x,y,phi_deg,mode\n" + rows)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    assert lines[0] == "x,y,phi_deg,mode,reachable,inv_kappa,psi_deg,valid"
    table = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    width = 8 if mode == 0 else 1
    table = table.reshape(len(x), width, 8)
    np.testing.assert_array_equal(table[:, :, 3], np.broadcast_to(np.arange(1, 9) if mode == 0 else mode, (len(x), width)))
    return {"reachable": table[:, 0, 4] == 1, "inv_kappa": table[:, :, 5], "psi_deg": table[:, :, 6],
            "valid": table[:, :, 7] == 1}


@pytest.mark.parametrize("options,kwargs", [
    ((), {}),
    (("--index", "A", "--length", "5", "--min-inv-kappa", "0.3", "--max-psi", "60"),
     {"index": "A", "length": 5.0, "min_inv_kappa": 0.3, "max_psi": 60.0}),
])
def test_all_modes_agree_with_the_cli_bit_for_bit(cli, options, kwargs):
    x, y, phi = random_poses(400, seed=11)
    ours = vam.Mechanism().indices(x, y, phi, **kwargs)
    theirs = cli_indices(cli, x, y, phi, 0, options)
    assert ours["reachable"].any() and not ours["reachable"].all()
    assert ours["valid"].any()
    for key in KEYS:
        np.testing.assert_array_equal(ours[key], theirs[key], err_msg=key)


def test_one_mode_agrees_with_the_cli_and_with_mode_zero(cli):
    x, y, phi = random_poses(100, seed=12)
    mech = vam.Mechanism()
    every = mech.indices(x, y, phi)
    for mode in (1, 5, 8):
        ours = mech.indices(x, y, phi, mode=mode)
        theirs = cli_indices(cli, x, y, phi, mode)
        assert ours["inv_kappa"].shape == x.shape
        np.testing.assert_array_equal(ours["inv_kappa"], theirs["inv_kappa"][:, 0])
        np.testing.assert_array_equal(ours["psi_deg"], theirs["psi_deg"][:, 0])
        np.testing.assert_array_equal(ours["valid"], theirs["valid"][:, 0])
        for key in ("inv_kappa", "psi_deg", "valid"):
            np.testing.assert_array_equal(ours[key], every[key][:, mode - 1])


def test_geometry_file_and_dict_agree_with_the_cli(cli, tmp_path):
    geometry = {"distal_lengths": [3.2, 3.1, 3.3], "drive": "parallelogram", "working_mode": "+-+"}
    path = tmp_path / "geometry.json"
    path.write_text(json.dumps(geometry))
    x, y, phi = random_poses(200, seed=13)
    from_dict = vam.Mechanism(geometry).indices(x, y, phi)
    from_file = vam.Mechanism(path).indices(x, y, phi)
    from_str = vam.Mechanism(str(path)).indices(x, y, phi)
    theirs = cli_indices(cli, x, y, phi, 0, ("--geometry", str(path)))
    default = vam.Mechanism().indices(x, y, phi)
    assert not np.array_equal(from_dict["inv_kappa"], default["inv_kappa"])
    for key in KEYS:
        np.testing.assert_array_equal(from_dict[key], theirs[key])
        np.testing.assert_array_equal(from_file[key], theirs[key])
        np.testing.assert_array_equal(from_str[key], theirs[key])


def test_shapes_and_broadcasting():
    mech = vam.Mechanism()
    scalar = mech.indices(5.0, 2.9, 10.0)
    assert scalar["reachable"].shape == () and scalar["inv_kappa"].shape == (8,)
    assert mech.indices(5.0, 2.9, 10.0, mode=2)["psi_deg"].shape == ()
    x = np.linspace(3, 7, 4).reshape(4, 1)
    y = np.linspace(1, 4, 3).reshape(1, 3)
    grid = mech.indices(x, y, 15.0)
    assert grid["reachable"].shape == (4, 3)
    assert grid["valid"].shape == (4, 3, 8) and grid["valid"].dtype == bool
    for i in range(4):
        for j in range(3):
            one = mech.indices(x[i, 0], y[0, j], 15.0)
            for key in KEYS:
                np.testing.assert_array_equal(grid[key][i, j], one[key])
    # Non-contiguous and integer input are converted, not misread.
    big = np.arange(20.0).reshape(4, 5)[:, ::2] * 0.3 + 3
    strided = mech.indices(big, big.T[:3, :].T * 0 + 2.5, 10, mode=1)
    copy = mech.indices(np.ascontiguousarray(big), np.full(big.shape, 2.5), 10, mode=1)
    np.testing.assert_array_equal(strided["inv_kappa"], copy["inv_kappa"])
    np.testing.assert_array_equal(mech.indices([5], [3], [10])["inv_kappa"], mech.indices([5.0], [3.0], [10.0])["inv_kappa"])
    empty = mech.indices(np.zeros((0, 2)), 0.0, 0.0)
    assert empty["inv_kappa"].shape == (0, 2, 8)


def test_unreachable_poses_get_the_worst_values_never_nan():
    x, y, phi = random_poses(20000, seed=14)
    r = vam.Mechanism().indices(x, y, phi)
    for key in ("inv_kappa", "psi_deg"):
        assert np.isfinite(r[key]).all()
    far = ~r["reachable"]
    assert far.sum() > 100
    assert (r["inv_kappa"][far] == 0).all() and (r["psi_deg"][far] == 90).all() and not r["valid"][far].any()
    assert ((r["inv_kappa"] >= 0) & (r["inv_kappa"] <= 1)).all()
    assert ((r["psi_deg"] >= 0) & (r["psi_deg"] <= 90)).all()
    # Validity is the thresholds (docs/conventions.md section 3), away from rounding at the boundary.
    clear = (np.abs(r["inv_kappa"] - 0.15) > 1e-9) & (np.abs(r["psi_deg"] - 75) > 1e-9)
    expected = r["reachable"][:, None] & (r["inv_kappa"] > 0.15) & (r["psi_deg"] < 75)
    np.testing.assert_array_equal(r["valid"][clear], expected[clear])


def test_threads_do_not_change_the_results():
    x, y, phi = random_poses(60000, seed=15)
    mech = vam.Mechanism()
    one = mech.indices(x, y, phi, threads=1)
    for threads in (2, 3, 0):
        other = mech.indices(x, y, phi, threads=threads)
        for key in KEYS:
            np.testing.assert_array_equal(one[key], other[key])


def test_the_mechanism_describes_itself():
    mech = vam.Mechanism({"proximal_lengths": [3.5, 3.5, 3.5]})
    assert mech.geometry["proximal_lengths"] == [3.5, 3.5, 3.5]
    assert mech.geometry["working_mode"] == "+++"
    assert vam.Mechanism().rho == pytest.approx(5 / np.sqrt(3), rel=1e-15)
    assert vam.Mechanism(mech.geometry).geometry == mech.geometry
    lo_x, lo_y, hi_x, hi_y = vam.Mechanism().reachable_box()
    assert lo_x < 5 < hi_x and lo_y < 2.9 < hi_y
    assert "proximal_lengths" in repr(mech)
    planning = [vam.plan, vam.trajectory, vam.demonstration_query] if hasattr(vam, "plan") else []
    for obj in [vam, vam.Mechanism, vam.Mechanism.indices, vam.Mechanism.workspace_tables, *planning]:
        assert obj.__doc__ and len(obj.__doc__) > 80, obj


def test_indices_release_the_gil():
    import threading
    import time

    x, y, phi = random_poses(400000, seed=16)
    mech = vam.Mechanism()
    span = []

    def work():
        t0 = time.perf_counter()
        mech.indices(x, y, phi, threads=1)
        span.extend((t0, time.perf_counter()))

    t = threading.Thread(target=work)
    seen = []
    t.start()
    while t.is_alive():  # pure Python: runs during the call only if the call releases the GIL
        seen.append(time.perf_counter())
        time.sleep(0.0005)
    t.join()
    start, end = span
    assert end - start > 0.02
    during = [s for s in seen if start + 0.01 < s < end - 0.005]
    assert len(during) > 5, (len(during), end - start)


def test_static_torque_ratio_agrees_with_the_cli(cli, tmp_path):
    geometry = {"dynamics": {"length_unit_m": 0.05, "proximal": {"mass": 0.25}, "distal": {"mass": 0.2},
                             "platform": {"mass": 0.5}, "gravity": [0.0, -9.81], "max_torque": 0.3}}
    path = tmp_path / "loaded.json"
    path.write_text(json.dumps(geometry))
    x, y, phi = random_poses(150, seed=14)
    ours = vam.Mechanism(geometry).indices(x, y, phi)
    rows = "".join(f"{a!r},{b!r},{c!r},0\n" for a, b, c in zip(x.tolist(), y.tolist(), phi.tolist()))
    p = run_cli(cli, ["indices", "--geometry", str(path)], stdin="x,y,phi_deg,mode\n" + rows)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    assert lines[0] == "x,y,phi_deg,mode,reachable,inv_kappa,psi_deg,valid,static_torque_ratio"
    fields = [line.split(",") for line in lines[1:]]
    theirs = np.array([float(f[8]) if len(f) > 8 and f[8] else np.nan for f in fields]).reshape(len(x), 8)
    ratio = ours["static_torque_ratio"]
    assert ratio.shape == (len(x), 8)
    np.testing.assert_array_equal(np.isnan(ratio), np.isnan(theirs))
    np.testing.assert_allclose(ratio[~np.isnan(ratio)], theirs[~np.isnan(theirs)], rtol=1e-12)
    assert (ratio[ours["valid"]] < 1.0).all()
    assert (ratio >= 1.0).any()
    assert "static_torque_ratio" not in vam.Mechanism().indices(x, y, phi)
