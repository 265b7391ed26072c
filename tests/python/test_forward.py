"""vam.forward_kinematics, Mechanism.forward_kinematics and Mechanism.track_forward
(docs/forward-kinematics.md): checked against an inverse kinematics written here in
numpy from the conventions (docs/conventions.md sections 1 and 2), not the library's."""

import numpy as np
import pytest

import vam
from conftest import run_cli

GEOMETRIES = {
    "paper": None,
    "parallelogram": {"drive": "parallelogram"},
    # Unequal links, another platform, a mixed working mode.
    "other": {"proximal_lengths": [3.2, 2.8, 3.0], "distal_lengths": [2.9, 3.3, 3.1],
              "platform_points": [[-2.2, -1.6], [2.7, -1.2], [0.1, 3.0]], "working_mode": "+-+"},
}

# Table 1: which legs drive delta_i in each mode (1-8).
DELTA = {1: (0, 0, 0), 2: (0, 0, 1), 3: (0, 1, 0), 4: (1, 0, 0), 5: (0, 1, 1), 6: (1, 1, 0), 7: (1, 0, 1), 8: (1, 1, 1)}


def signs(working_mode):
    return np.array([1.0 if c == "+" else -1.0 for c in working_mode])


def inverse(geometry, x, y, phi_deg, working_mode, modes, margin=0.0):
    """The actuated joints (degrees, shape (N, 3)) of poses in a working mode and modes
    (arrays of N), and whether each pose is reachable with |cos| of every elbow triangle
    angle at most 1 - margin."""
    a = np.array(geometry["base_points"])
    c = np.array(geometry["platform_points"])
    l1 = np.array(geometry["proximal_lengths"])
    l2 = np.array(geometry["distal_lengths"])
    s = signs(working_mode) if isinstance(working_mode, str) else np.array([signs(w) for w in working_mode])
    s = np.broadcast_to(s, (len(x), 3))
    phi = np.radians(phi_deg)[:, None]
    cx = x[:, None] + np.cos(phi) * c[:, 0] - np.sin(phi) * c[:, 1]
    cy = y[:, None] + np.sin(phi) * c[:, 0] + np.cos(phi) * c[:, 1]
    dx, dy = cx - a[:, 0], cy - a[:, 1]
    d = np.hypot(dx, dy)
    cos_g = (l1 ** 2 + d ** 2 - l2 ** 2) / (2 * l1 * np.maximum(d, 1e-300))
    ok = np.all(np.abs(cos_g) <= 1 - margin, axis=1) & np.all(d > 1e-9, axis=1)
    g = np.arccos(np.clip(cos_g, -1, 1))
    alpha = np.arctan2(dy, dx) + s * g  # "+": B_i counter-clockwise of A_iC_i
    bx, by = a[:, 0] + l1 * np.cos(alpha), a[:, 1] + l1 * np.sin(alpha)
    theta = np.arctan2(cy - by, cx - bx)  # the direction of B_iC_i
    second = theta if geometry["drive"] == "parallelogram" else theta - alpha
    delta = np.array([DELTA[int(m)] for m in modes], dtype=bool)
    return np.degrees(np.where(delta, second, alpha)), ok


def wrapped_deg(a):
    return (np.asarray(a) + 180.0) % 360.0 - 180.0


def random_readings(mech, n, seed, margin=0.05):
    rng = np.random.default_rng(seed)
    g = mech.geometry
    x = rng.uniform(3.0, 7.0, 4 * n)
    y = rng.uniform(1.0, 5.0, 4 * n)
    phi = rng.uniform(-40.0, 40.0, 4 * n)
    modes = np.tile(np.arange(1, 9), n)[: 4 * n]
    q, ok = inverse(g, x, y, phi, g["working_mode"], modes, margin)
    keep = np.flatnonzero(ok)[:n]
    assert len(keep) == n
    return x[keep], y[keep], phi[keep], modes[keep], q[keep]


@pytest.mark.parametrize("name", sorted(GEOMETRIES))
def test_every_solution_gives_its_reading_back_and_the_pose_is_among_them(name):
    mech = vam.Mechanism(GEOMETRIES[name])
    g = mech.geometry
    x, y, phi, modes, q = random_readings(mech, 2000, seed=11)
    r = mech.forward_kinematics(modes, q)
    assert r["offsets"][0] == 0 and r["offsets"][-1] == len(r["x"]) and len(r["offsets"]) == len(modes) + 1
    assert np.all(np.diff(r["row"]) >= 0)
    assert np.array_equal(np.diff(r["offsets"]), np.bincount(r["row"], minlength=len(modes)))
    assert np.all(r["row"] == np.repeat(np.arange(len(modes)), np.diff(r["offsets"])))
    # Every solution, by the inverse kinematics here, in its own working mode.
    rows = r["row"]
    q_back, ok = inverse(g, r["x"], r["y"], r["phi_deg"], list(r["working_mode"]), modes[rows])
    assert np.all(ok)
    assert np.max(np.abs(wrapped_deg(q_back - q[rows]))) < 1e-7
    # The pose drawn is a solution, in the mechanism's working mode (away from forward
    # singularities, where 1e-9 in the readings is more in the pose).
    found = 0
    for k in range(len(modes)):
        s = slice(r["offsets"][k], r["offsets"][k + 1])
        d = np.maximum(np.hypot(r["x"][s] - x[k], r["y"][s] - y[k]), np.abs(wrapped_deg(r["phi_deg"][s] - phi[k])))
        if r["near_singularity"][s].any():
            continue
        assert d.size and d.min() < 1e-6, (k, x[k], y[k], phi[k], modes[k])
        assert r["working_mode"][s][np.argmin(d)] == g["working_mode"]
        found += 1
    assert found > 1800
    assert np.all((r["inv_kappa"] >= 0) & (r["inv_kappa"] <= 1))
    assert np.all((r["psi_deg"] >= 0) & (r["psi_deg"] <= 90))


def test_one_reading_is_the_vectorised_call_and_the_working_mode_filter_keeps_a_subset():
    geometry = GEOMETRIES["other"]
    mech = vam.Mechanism(geometry)
    _, _, _, modes, q = random_readings(mech, 50, seed=3)
    many = mech.forward_kinematics(modes, q)
    kept = mech.forward_kinematics(modes, q, working_mode="+-+")
    assert set(kept["working_mode"]) <= {"+-+"} and len(kept["x"]) > 0
    assert np.array_equal(kept["x"], many["x"][many["working_mode"] == "+-+"])
    for k in range(len(modes)):
        one = vam.forward_kinematics(int(modes[k]), q[k], geometry)
        s = slice(many["offsets"][k], many["offsets"][k + 1])
        for key in ("x", "y", "phi_deg", "working_mode", "inv_kappa", "psi_deg", "parallel_singularity"):
            assert np.array_equal(one[key], many[key][s]), key
        assert one["near_singularity"] == bool(many["near_singularity"][s].any()) or s.start == s.stop
    # Split over threads (5000 readings a thread at least) the answer is the same.
    _, _, _, modes, q = random_readings(mech, 16000, seed=4)
    one, three = mech.forward_kinematics(modes, q, threads=1), mech.forward_kinematics(modes, q, threads=3)
    assert one.keys() == three.keys()
    for key in one:
        assert np.array_equal(one[key], three[key]), key
    # A reading with no solution is no error.
    none = vam.forward_kinematics(1, [10, 20, 30])
    assert len(none["x"]) == 0 and none["working_mode"].shape == (0,)


@pytest.mark.parametrize("name", ["paper", "parallelogram"])
def test_tracking_gives_a_path_with_a_switch_back(name):
    mech = vam.Mechanism(GEOMETRIES[name])
    g = mech.geometry
    t = np.linspace(0.0, 1.0, 400)
    x, y, phi = 4.6 + 0.8 * t, 2.6 + 0.4 * np.sin(3 * t), 12.0 + 10.0 * t
    modes = np.where(t < 0.5, 1, 8)
    q, ok = inverse(g, x, y, phi, g["working_mode"], modes, 0.02)
    assert np.all(ok)
    q += 360.0 * np.arange(3)  # whole turns added to a reading change nothing
    tr = mech.track_forward(modes, q, (x[0], y[0], phi[0]))
    assert len(tr["x"]) == len(x)
    assert max(np.abs(tr["x"] - x).max(), np.abs(tr["y"] - y).max(), np.abs(tr["phi_deg"] - phi).max()) < 1e-9
    assert set(tr["working_mode"]) == {g["working_mode"]}
    assert tr["step"][0] < 1e-9 and np.all(tr["step"][1:] > 0)
    # A jump of the readings is refused naming its row (0-based, the index into q).
    jump = np.concatenate([q[:3], q[-1:]])
    with pytest.raises(ValueError, match=r"^q\[3\]: (no nearby solution|ambiguous)"):
        mech.track_forward(modes[[0, 1, 2, -1]], jump, (x[0], y[0], phi[0]))
    with pytest.raises(ValueError, match=r"^start: "):
        mech.track_forward(modes, q, (x[0] + 0.1, y[0], phi[0]))


def test_bad_input_raises_value_error_naming_the_value():
    mech = vam.Mechanism()
    cases = [
        (lambda: vam.forward_kinematics(9, [1, 2, 3]), r"^mode: .*got 9"),
        (lambda: vam.forward_kinematics(0, [1, 2, 3]), r"^mode: "),
        (lambda: vam.forward_kinematics(2.5, [1, 2, 3]), r"^mode: "),
        (lambda: vam.forward_kinematics("1", [1, 2, 3]), r"^mode: "),
        (lambda: vam.forward_kinematics(1, [1, float("nan"), 3]), r"^q_deg\[1\]: .*nan"),
        (lambda: vam.forward_kinematics(1, [1, 2]), r"^q_deg: "),
        (lambda: vam.forward_kinematics(1, ["a", 2, 3]), r"^q_deg: "),
        (lambda: vam.forward_kinematics(1, [1, 2, 3], {"distal_lengths": [0, 3, 3]}), r"distal_lengths\[0\]"),
        (lambda: vam.forward_kinematics(1, [1, 2, 3], working_mode="+x+"), r"^working_mode: "),
        (lambda: mech.forward_kinematics([1, 9], [[1, 2, 3], [1, 2, 3]]), r"^modes\[1\]: .*got 9"),
        (lambda: mech.forward_kinematics([1, 2.5], [[1, 2, 3], [1, 2, 3]]), r"^modes\[1\]: .*2\.5"),
        (lambda: mech.forward_kinematics([1, 2], [[1, 2, 3], [1, 2, np.inf]]), r"^q\[1, 2\]: .*inf"),
        (lambda: mech.forward_kinematics([1, 2], [[1, 2, 3]]), r"^q: .*shape"),
        (lambda: mech.forward_kinematics([[1, 2]], [[1, 2, 3]]), r"^modes: "),
        (lambda: mech.forward_kinematics([1], [[1, 2, 3]], threads=-1), r"^threads: "),
        (lambda: mech.track_forward([1], [[1, 2, 3]], (5, 2.5)), r"^start: "),
        (lambda: mech.track_forward([], np.zeros((0, 3)), (5, 2.5, 0)), r"^modes: "),
        (lambda: mech.track_forward([1], [[1, 2, 3]], (5, 2.5, float("nan"))), r"^start"),
    ]
    for call, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            call()


def test_the_program_writes_the_same_solutions(cli, tmp_path):
    mech = vam.Mechanism(GEOMETRIES["parallelogram"])
    _, _, _, modes, q = random_readings(mech, 200, seed=5)
    (tmp_path / "g.json").write_text('{"drive": "parallelogram"}')
    text = "mode,q1,q2,q3\n" + "".join(f"{m},{a!r},{b!r},{c!r}\n" for m, (a, b, c) in zip(modes, q))
    process = run_cli(cli, ["forward", "--geometry", str(tmp_path / "g.json")], stdin=text)
    assert process.returncode == 0, process.stderr
    lines = process.stdout.splitlines()
    assert lines[0] == "row,x,y,phi_deg,working_mode,inv_kappa,psi_deg,near_singular"
    rows = [line.split(",") for line in lines[1:]]
    r = mech.forward_kinematics(modes, q)
    assert [int(f[0]) - 1 for f in rows] == r["row"].tolist()  # the program's rows are 1-based
    for k, key in ((1, "x"), (2, "y"), (3, "phi_deg"), (5, "inv_kappa"), (6, "psi_deg")):
        assert [float(f[k]) for f in rows] == r[key].tolist(), key
    assert [f[4] for f in rows] == r["working_mode"].tolist()
