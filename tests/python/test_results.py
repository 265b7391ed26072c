"""What a Python user does with results: write them as JSON, pass poses as one array,
read a roadmap's repr, and follow a no-path reason in Python's own spelling."""

import json

import numpy as np
import pytest

import vam
from conftest import needs_planner, run_cli


@needs_planner
def test_a_timed_plan_goes_through_json_with_its_arrays_as_lists():
    plan = vam.plan(iterations=300, seed=2, trajectory={"dt": 0.05})
    with pytest.raises(TypeError):
        json.dumps(plan)  # numpy arrays: json needs the module's default
    back = json.loads(vam.to_json(plan, indent=1))
    tr = plan["trajectory"]
    assert back["trajectory"]["q"] == tr["q"].tolist()
    assert back["trajectory"]["t"] == tr["t"].tolist()
    assert back["cost"] == plan["cost"] and back["waypoints"] == plan["waypoints"]
    assert json.loads(json.dumps(plan, default=vam.json_default)) == back
    with pytest.raises(TypeError, match="object is not JSON serializable|not JSON serializable"):
        vam.to_json({"a": object()})


def test_poses_as_one_array_give_the_same_indices_as_three_columns():
    mech = vam.Mechanism()
    rng = np.random.default_rng(4)
    poses = np.column_stack([rng.uniform(3, 7, 50), rng.uniform(1, 5, 50), rng.uniform(-40, 40, 50)])
    for mode in (0, 3):
        a = mech.indices(poses, mode=mode)
        b = mech.indices(poses[:, 0], poses[:, 1], poses[:, 2], mode)
        assert a.keys() == b.keys()
        for key in a:
            np.testing.assert_array_equal(a[key], b[key])
    # A (2, 5, 3) array keeps its leading shape.
    assert mech.indices(poses[:10].reshape(2, 5, 3), mode=1)["inv_kappa"].shape == (2, 5)


def test_poses_in_the_wrong_form_are_named():
    mech = vam.Mechanism()
    poses = np.zeros((4, 3))
    with pytest.raises(ValueError, match="phi_deg: is missing.*mode=1"):
        mech.indices(poses, 1)  # the mode taken for y
    with pytest.raises(ValueError, match=r"x: .*\(\.\.\., 3\) array.*shape \(4, 2\)"):
        mech.indices(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="y: is missing"):
        mech.indices(poses, phi_deg=0.0)


@needs_planner
def test_a_roadmap_says_what_it_holds():
    rm = vam.Roadmap.build(samples=300, seed=3, min_inv_kappa=0.2)
    text = repr(rm)
    stats = rm.stats
    assert text.startswith("<vam.Roadmap: ") and text.endswith(">")
    for key in ("poses", "nodes", "motion_edges", "switch_edges"):
        assert f"{stats[key]} {key.replace('_', ' ')}" in text
    assert "min_inv_kappa 0.2" in text and "max_psi 75" in text


@needs_planner
def test_the_lattice_reason_names_python_arguments_not_flags(cli, tmp_path):
    plan = vam.plan(planner="lattice", max_memory=16, planner_params={"xy_resolution": 0.01}, time=30)
    assert plan["status"] == "no_path"
    reason = plan["reason"]
    assert "(max_memory)" in reason and "(planner_params xy_resolution=" in reason
    assert "--" not in reason
    p = run_cli(cli, ["plan", "--planner", "lattice", "--max-memory", "16", "--planner-param", "xy_resolution=0.01",
                      "--time", "30", "--out", "p.json"], cwd=tmp_path)
    assert p.returncode == 2, p.stderr
    cli_reason = json.loads((tmp_path / "p.json").read_text())["reason"]
    assert "(--max-memory)" in cli_reason and "(--planner-param xy_resolution=" in cli_reason
    # The same words otherwise.
    assert cli_reason.replace("--max-memory", "max_memory").replace("--planner-param", "planner_params") == reason


def test_compliance_takes_poses_as_one_array_too():
    from pathlib import Path
    geometry = Path(__file__).resolve().parents[2] / "examples" / "geometries" / "tabletop_stiff.json"
    mech = vam.Mechanism(str(geometry))
    x0, y0, x1, y1 = mech.reachable_box()  # (x_min, y_min, x_max, y_max)
    poses = np.array([[(x0 + x1) / 2, (y0 + y1) / 2, 0.0], [(x0 + x1) / 2 + 0.1, (y0 + y1) / 2 - 0.1, 5.0]])
    a = mech.compliance(poses, mode=2)
    b = mech.compliance(poses[:, 0], poses[:, 1], poses[:, 2], 2)
    np.testing.assert_array_equal(a, b)
    assert a.shape == (2, 3, 3) and np.isfinite(a).all()


@needs_planner
def test_roadmap_build_reads_the_same_options_as_the_program(cli, tmp_path):
    # The table's bounds and words, in Python's spelling and in the program's.
    for kwargs, flags, named, words in (
            ({"neighbours": 0}, ["--neighbours", "0"], "neighbours", "below the bound 1"),
            ({"samples": 0}, ["--samples", "0"], "samples", "below the bound 1"),
            ({"max_memory": 1}, ["--max-memory", "1"], "max_memory", "below the bound 16"),
            ({"seed": 2 ** 33}, ["--seed", str(2 ** 33)], "seed", "above the bound 4294967295"),
            ({"time": 1, "samples": 10}, ["--time", "1", "--samples", "10"], "samples", "not both")):
        with pytest.raises(ValueError, match=words) as e:
            vam.Roadmap.build(**kwargs)
        assert str(e.value).startswith(named + ":"), str(e.value)
        p = run_cli(cli, ["roadmap", "build", *flags, "--out", "r.bin"], cwd=tmp_path)
        assert p.returncode == 3 and f"--{named.replace('_', '-')}: " in p.stderr and words in p.stderr, p.stderr
    with pytest.raises(ValueError, match="unknown key"):
        vam.Roadmap.build(out="r.bin")  # the program's output flag, not Python's
    rm = vam.Roadmap.build(samples=200, seed=2, max_memory=32)
    p = run_cli(cli, ["roadmap", "build", "--samples", "200", "--seed", "2", "--max-memory", "32", "--out", "r.bin"],
                cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    def counts(stats):
        return {k: v for k, v in stats.items() if k != "build_time_s"}
    assert counts(vam.Roadmap.load(tmp_path / "r.bin").stats) == counts(rm.stats)
