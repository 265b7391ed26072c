"""mech.compliance and mech.deflection (docs/elastostatics.md): C symmetric positive
definite, d = C w, the scaling of C with the stiffnesses, broadcasting like
mech.indices, +inf (never NaN) where C is unbounded, the same numbers as
`vam indices --process-wrench`, and ValueError naming the bad value."""

import copy
import json
import os

import numpy as np
import pytest

import vam
from conftest import random_poses, run_cli

STIFF = os.path.join(os.environ.get("VAM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")),
                     "examples", "geometries", "tabletop_stiff.json")


@pytest.fixture(scope="module")
def geometry():
    with open(STIFF) as f:
        return json.load(f)


@pytest.fixture(scope="module")
def mech(geometry):
    return vam.Mechanism(geometry)


def bounded(c):
    """The poses (and modes) where C is finite."""
    return np.isfinite(c).all(axis=(-2, -1))


def test_compliance_is_symmetric_positive_definite(mech):
    x, y, phi = random_poses(400, seed=11)
    c = mech.compliance(x, y, phi)
    assert c.shape == (400, 8, 3, 3)
    ok = bounded(c)
    assert ok.sum() > 400, "most poses are reachable in most modes"
    assert not np.isnan(c).any()
    good = c[ok]
    scale = np.abs(good).max(axis=(-2, -1))[:, None, None]
    assert np.all(np.abs(good - np.swapaxes(good, -1, -2)) <= 1e-12 * scale)
    # Flexible links and actuators everywhere: no direction is rigid.
    assert np.all(np.linalg.eigvalsh(0.5 * (good + np.swapaxes(good, -1, -2)))[:, 0] > 0.0)
    # Where C is unbounded every entry is +inf.
    assert np.all(c[~ok] == np.inf)


def test_deflection_is_c_times_w(mech):
    x, y, phi = random_poses(300, seed=12)
    w = (3.0, -20.0, 0.7)
    c = mech.compliance(x, y, phi)
    d = mech.deflection(x, y, phi, 0, w)
    assert d.shape == (300, 8, 3)
    ok = bounded(c)
    expected = c[ok] @ np.array(w)
    assert np.allclose(d[ok], expected, rtol=1e-9, atol=1e-15 * np.abs(expected).max())
    # The load does positive work on the deflection it causes.
    assert np.all(d[ok] @ np.array(w) > 0.0)
    assert np.all(d[~ok] == np.inf)
    # One mode at a time is the same as that mode of all eight.
    for mode in (1, 5, 8):
        one = mech.deflection(x, y, phi, mode, w)
        assert one.shape == (300, 3)
        assert np.array_equal(one, d[:, mode - 1]), mode
        assert np.array_equal(mech.compliance(x, y, phi, mode), c[:, mode - 1]), mode


def test_doubling_every_stiffness_halves_c(geometry):
    doubled = copy.deepcopy(geometry)
    e = doubled["elastostatics"]
    e["actuator_stiffness"] *= 2
    for link in ("proximal", "distal"):
        e[link] = {k: 2 * v for k, v in e[link].items()}
    x, y, phi = random_poses(200, seed=13)
    c = vam.Mechanism(geometry).compliance(x, y, phi)
    c2 = vam.Mechanism(doubled).compliance(x, y, phi)
    ok = bounded(c)
    assert np.array_equal(ok, bounded(c2))
    assert np.allclose(c2[ok], 0.5 * c[ok], rtol=1e-12, atol=1e-14 * np.abs(c[ok]).max())


def test_broadcasting_gives_the_scalar_calls(mech):
    xs = np.array([4.2, 5.0, 6.1, 100.0])
    ys = np.array([[0.9], [2.9]])
    c = mech.compliance(xs, ys, 10.0, 3)
    assert c.shape == (2, 4, 3, 3)
    d = mech.deflection(xs, ys, 10.0, 0, [0.0, -20.0, 0.0])
    assert d.shape == (2, 4, 8, 3)
    for i in range(2):
        for j in range(4):
            assert np.array_equal(c[i, j], mech.compliance(xs[j], ys[i, 0], 10.0, 3))
            assert np.array_equal(d[i, j], mech.deflection(xs[j], ys[i, 0], 10.0, 0, (0, -20, 0)))
    assert mech.compliance(5.0, 2.9, 10.0, 1).shape == (3, 3)
    assert mech.compliance(5.0, 2.9, 10.0).shape == (8, 3, 3)
    assert mech.deflection(5.0, 2.9, 10.0, 2, (1, 2, 3)).shape == (3,)
    assert mech.compliance([], [], []).shape == (0, 8, 3, 3)
    # The unreachable pose (x = 100) is +inf, never NaN.
    assert np.all(c[:, 3] == np.inf) and np.all(d[:, 3] == np.inf)


def test_the_same_numbers_as_vam_indices(cli, mech, tmp_path):
    x, y, phi = random_poses(30, seed=14)
    rows = "x,y,phi_deg,mode\n" + "".join(f"{a!r},{b!r},{c!r},0\n" for a, b, c in zip(x, y, phi))
    process = run_cli(cli, ["indices", "--geometry", STIFF, "--process-wrench", "3,-20,0.7"], stdin=rows, cwd=tmp_path)
    assert process.returncode == 0, process.stderr
    lines = process.stdout.strip().splitlines()
    header = lines[0].split(",")
    assert header[-3:] == ["dx", "dy", "dphi_deg"]
    d = mech.deflection(x, y, phi, 0, (3, -20, 0.7)).reshape(-1, 3)
    unit = mech.geometry["elastostatics"].get("length_unit_m", mech.geometry["dynamics"]["length_unit_m"])
    for k, line in enumerate(lines[1:]):
        fields = line.split(",")[-3:]
        if not np.isfinite(d[k]).all():
            assert fields == ["", "", ""], k
            continue
        csv = np.array([float(fields[0]) * unit, float(fields[1]) * unit, np.radians(float(fields[2]))])
        assert np.allclose(csv, d[k], rtol=1e-12, atol=0.0), k


def test_bad_input_raises_value_error_naming_the_value(mech):
    with pytest.raises(ValueError, match=r"^mode: must be 1 to 8, or 0 for all eight, got 9"):
        mech.compliance(5, 2.9, 10, 9)
    with pytest.raises(ValueError, match=r"^mode: .*got -1"):
        mech.deflection(5, 2.9, 10, -1, (0, 1, 0))
    with pytest.raises(ValueError, match=r"^x\[1\]: must be a finite number, got nan"):
        mech.compliance([5, np.nan], 2.9, 10)
    with pytest.raises(ValueError, match=r"^phi_deg: must be a number or an array of numbers"):
        mech.compliance(5, 2.9, "ten")
    with pytest.raises(ValueError, match=r"^x, y, phi_deg: shapes do not broadcast"):
        mech.compliance([1, 2], [1, 2, 3], 0)
    with pytest.raises(ValueError, match=r"^wrench: must be \(fx, fy, mz\), three numbers"):
        mech.deflection(5, 2.9, 10, 1, (0, 1))
    with pytest.raises(ValueError, match=r"^wrench: must be"):
        mech.deflection(5, 2.9, 10, 1, "abc")
    with pytest.raises(ValueError, match=r"^wrench\[1\] \(fy\): must be a finite number, got inf"):
        mech.deflection(5, 2.9, 10, 1, (0, np.inf, 0))
    with pytest.raises(ValueError, match=r"^threads: must be 0"):
        mech.compliance(5, 2.9, 10, threads=-1)
    for rigid in (vam.Mechanism(), vam.Mechanism({"drive": "parallelogram"})):
        with pytest.raises(ValueError, match=r"^geometry: compliance needs an elastostatics object"):
            rigid.compliance(5, 2.9, 10)
        with pytest.raises(ValueError, match=r"^geometry: deflection needs an elastostatics object"):
            rigid.deflection(5, 2.9, 10, 1, (0, -20, 0))
