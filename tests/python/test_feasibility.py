"""Joint limits (geometry) and scenes (obstacles) through indices and plan (docs/conventions.md section 7)."""

import json

import numpy as np
import pytest

import vam
from conftest import cli_message, needs_planner, random_poses, run_cli
from test_plan import assert_path_valid

FAR_AWAY = {"obstacles": [{"circle": {"center": [100, 100], "radius": 1}}], "self_interference": False}


def test_no_limits_and_no_scene_add_no_keys():
    r = vam.Mechanism().indices(5, 2.9, 10)
    assert set(r) == {"reachable", "inv_kappa", "psi_deg", "valid"}


def test_joint_limits_make_poses_infeasible_in_every_mode():
    x, y, phi = random_poses(5000, seed=21)
    free = vam.Mechanism().indices(x, y, phi)
    limited_mech = vam.Mechanism({"joint_limits": {"elbow": [-100, 100]}})
    assert limited_mech.geometry["joint_limits"]["elbow"]
    limited = limited_mech.indices(x, y, phi)
    inside = limited["within_limits"]
    assert inside.shape == x.shape and inside.dtype == bool
    assert (inside & free["reachable"]).any() and (~inside & free["reachable"]).any()
    assert not (inside & ~free["reachable"]).any()
    # The indices stay those of the mechanism; validity adds the limits.
    np.testing.assert_array_equal(limited["inv_kappa"], free["inv_kappa"])
    np.testing.assert_array_equal(limited["valid"], free["valid"] & inside[:, None])
    np.testing.assert_array_equal(limited["collision_free"], free["reachable"])  # no scene: nothing to hit


def test_a_scene_as_dict_or_file(tmp_path):
    x, y, phi = random_poses(3000, seed=22)
    mech = vam.Mechanism()
    free = mech.indices(x, y, phi)
    far = mech.indices(x, y, phi, scene=FAR_AWAY)
    np.testing.assert_array_equal(far["collision_free"], free["reachable"])
    np.testing.assert_array_equal(far["valid"], free["valid"])
    # A disc at the middle of the workspace, on every layer: some poses hit it.
    disc = {"obstacles": [{"circle": {"center": [5, 2.9], "radius": 0.3}}], "self_interference": False}
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(disc))
    hit = mech.indices(x, y, phi, scene=disc)
    np.testing.assert_array_equal(hit["collision_free"], mech.indices(x, y, phi, scene=path)["collision_free"])
    blocked = free["reachable"] & ~hit["collision_free"]
    assert blocked.any() and (free["reachable"] & hit["collision_free"]).any()
    assert not hit["valid"][blocked].any()
    # The platform is a filled triangle about P: P on the disc always collides.
    at_disc = mech.indices(np.full(50, 5.0), np.full(50, 2.9), np.linspace(-30, 30, 50), scene=disc)
    assert at_disc["reachable"].all() and not at_disc["collision_free"].any()


@pytest.mark.parametrize("scene,message", [
    ({"obstacles": [{"circle": {"center": [0, 0], "radius": -1}}]}, r"^scene obstacle 1: circle radius must be positive"),
    ({"obstacles": [{"polygon": [[0, 0], [1, 0]]}]}, r"^scene obstacle 1: polygon has 2 vertices"),
    ({"link_radius": -0.1}, r"^scene.link_radius: must not be negative"),
    ({"walls": []}, r"^scene.walls: unknown key"),
    (42, r"^scene: must be None, a scene file path or a dict"),
    ("/nonexistent/scene.json", r"^/nonexistent/scene.json: cannot be read"),
])
def test_bad_scenes_raise_value_error_naming_the_item(scene, message):
    with pytest.raises(ValueError, match=message):
        vam.Mechanism().indices(5, 2.9, 10, scene=scene)
    if hasattr(vam, "plan"):
        with pytest.raises(ValueError, match=message):
            vam.plan((4.6, 2.6, 12), (5.5, 2.7, 22), scene=scene, iterations=10)


def test_bad_joint_limits_raise_value_error_naming_the_joint():
    with pytest.raises(ValueError, match=r"^geometry.joint_limits"):
        vam.Mechanism({"joint_limits": {"elbow": [10, -10]}})


@needs_planner
def test_plans_keep_out_of_obstacles_and_limits():
    start, goal = (4.6, 2.6, 12), (5.5, 2.7, 22)
    plan = vam.plan(start, goal, scene=FAR_AWAY, iterations=300)
    assert plan["status"] == "solved"
    disc = {"obstacles": [{"circle": {"center": [4.6, 2.6], "radius": 0.2}}]}
    with pytest.raises(ValueError, match=r"^start: .*obstacle 1"):
        vam.plan(start, goal, scene=disc, iterations=10)
    # This start bends an elbow past 100 degrees.
    geometry = {"joint_limits": {"elbow": [-100, 100]}}
    assert not vam.Mechanism(geometry).indices(*start)["within_limits"]
    with pytest.raises(ValueError, match=r"^start: elbow of leg \d at -?[0-9.]+° is outside \[-100, 100\]$"):
        vam.plan(start, goal, geometry=geometry, iterations=10)
    wide = {"joint_limits": {"elbow": [-170, 170]}}
    plan = vam.plan(start, goal, geometry=wide, iterations=300)
    assert plan["status"] == "solved"
    assert_path_valid(plan, vam.Mechanism(wide))
    # A disc that a distal link sweeps on the straight motion from start to goal
    # (found by a seeded search): the plan goes around it.
    wall = {"obstacles": [{"circle": {"center": [2.9265, 0.8193], "radius": 0.12}, "layers": [1]}]}
    mech = vam.Mechanism()
    t = np.linspace(0, 1, 101)
    straight = mech.indices(4.6 + 0.9 * t, 2.6 + 0.1 * t, 12 + 10 * t, scene=wall)["collision_free"]
    assert straight[0] and straight[-1] and not straight.all()
    around = vam.plan(start, goal, scene=wall, iterations=1500)
    assert around["status"] == "solved"
    assert around["length"] > vam.plan(start, goal, iterations=1500)["length"]
    assert_path_valid(around, mech, scene=wall)


def test_feasibility_columns_agree_with_the_cli(cli, tmp_path):
    geometry = {"joint_limits": {"elbow": [-150, 150], "platform": [-170, 170]}}
    scene = {"obstacles": [{"circle": {"center": [5, 2.9], "radius": 0.3}},
                           {"polygon": [[2, 5], [3, 5], [3, 6]], "layers": [1]}],
             "link_radius": 0.08, "clearance": 0.02}
    (tmp_path / "g.json").write_text(json.dumps(geometry))
    (tmp_path / "s.json").write_text(json.dumps(scene))
    x, y, phi = random_poses(300, seed=24)
    rows = "".join(f"{a!r},{b!r},{c!r},0\n" for a, b, c in zip(x.tolist(), y.tolist(), phi.tolist()))
    p = run_cli(cli, ["indices", "--geometry", "g.json", "--scene", "s.json"], stdin="x,y,phi_deg,mode\n" + rows,
                cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    assert lines[0] == "x,y,phi_deg,mode,reachable,inv_kappa,psi_deg,valid,within_limits,collision_free"
    table = np.array([[float(v) for v in line.split(",")] for line in lines[1:]]).reshape(len(x), 8, 10)
    ours = vam.Mechanism(tmp_path / "g.json").indices(x, y, phi, scene=tmp_path / "s.json")
    np.testing.assert_array_equal(ours["reachable"], table[:, 0, 4] == 1)
    np.testing.assert_array_equal(ours["inv_kappa"], table[:, :, 5])
    np.testing.assert_array_equal(ours["psi_deg"], table[:, :, 6])
    np.testing.assert_array_equal(ours["valid"], table[:, :, 7] == 1)
    np.testing.assert_array_equal(ours["within_limits"], table[:, 0, 8] == 1)
    np.testing.assert_array_equal(ours["collision_free"], table[:, 0, 9] == 1)
    reachable = ours["reachable"]
    for key in ("within_limits", "collision_free"):
        assert (ours[key] & reachable).any() and (~ours[key] & reachable).any(), key


def test_bad_scene_files_raise_the_cli_message(cli, tmp_path):
    bad = {"obstacles": [{"circle": {"center": [1, 1], "radius": 1}}, {"polygon": [[0, 0], [1, 1], [1, 0], [0, 1]]}]}
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    p = run_cli(cli, ["indices", "--scene", "bad.json"], stdin="x,y,phi_deg,mode\n", cwd=tmp_path)
    expected = cli_message(p)
    with pytest.raises(ValueError) as error:
        vam.Mechanism().indices(5, 2.9, 10, scene=str(tmp_path / "bad.json"))
    assert str(error.value) == expected.replace("bad.json", str(tmp_path / "bad.json"), 1)
    assert "obstacle 2" in expected
