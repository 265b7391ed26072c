"""vam.Roadmap: build, save, load (repaired for another scene), plan from several threads;
damaged files name their cause."""

import json
import threading

import pytest

import vam
from conftest import needs_planner, run_cli
from test_plan import assert_path_valid

pytestmark = needs_planner

START, GOAL = (4.2, 0.25, 10.0), (7.65, 3.6, 10.0)


@pytest.fixture(scope="module")
def roadmap():
    return vam.Roadmap.build(samples=5000, seed=2)


def test_plan_from_a_roadmap_is_a_plan_dict(roadmap):
    p = roadmap.plan(START, GOAL)
    assert p["status"] == "solved"
    assert p["planner"] == "roadmap"
    assert p["switches"] >= 1
    assert p["waypoints"][0]["x"] == START[0] and p["waypoints"][-1]["y"] == GOAL[1]
    assert roadmap.stats["samples"] == 5000 and roadmap.stats["poses"] > 0


def test_save_load_gives_the_same_plans(roadmap, tmp_path):
    path = tmp_path / "rm.bin"
    roadmap.save(path)
    loaded = vam.Roadmap.load(path)
    assert loaded.plan(START, GOAL) ["waypoints"] == roadmap.plan(START, GOAL)["waypoints"]
    assert loaded.stats["poses"] == roadmap.stats["poses"]


def test_save_keeps_special_files_links_and_permissions(roadmap, tmp_path):
    """save() goes through the one output writer: it never replaces what is not a
    regular file, writes through a symlink, and keeps a file's permissions."""
    import os
    import stat

    # A 0600 file stays 0600.
    private = tmp_path / "private.bin"
    private.write_bytes(b"old")
    os.chmod(private, 0o600)
    roadmap.save(private)
    assert stat.S_IMODE(os.stat(private).st_mode) == 0o600
    data = private.read_bytes()
    assert vam.Roadmap.load(private).stats["poses"] == roadmap.stats["poses"]
    # A symlink stays a symlink; the file it names gets the roadmap.
    target = tmp_path / "target.bin"
    target.write_bytes(b"old")
    link = tmp_path / "link.bin"
    link.symlink_to(target)
    roadmap.save(link)
    assert link.is_symlink() and target.read_bytes() == data
    # A FIFO is written in place (read on another thread), never replaced by a file.
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(open(fifo, "rb").read()))
    reader.start()
    roadmap.save(fifo)
    reader.join(timeout=30)
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert received == [data]
    # A full device: the write fails, and the device is still a device.
    if os.path.exists("/dev/full"):
        with pytest.raises(RuntimeError, match="/dev/full"):
            roadmap.save("/dev/full")
        assert stat.S_ISCHR(os.stat("/dev/full").st_mode)
    # A folder where the file should go: refused, the folder untouched, no temporary left.
    folder = tmp_path / "dir.bin"
    folder.mkdir()
    with pytest.raises(RuntimeError, match="directory"):
        roadmap.save(folder)
    assert folder.is_dir() and not any(p.name.startswith("dir.bin.tmp") for p in tmp_path.iterdir())


def test_plans_from_several_threads_at_once(roadmap):
    alone = roadmap.plan(START, GOAL)["cost"]
    costs = []

    def work():
        for _ in range(3):
            costs.append(roadmap.plan(START, GOAL)["cost"])

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert costs == [alone] * 12


def test_damaged_files_and_bad_arguments_are_value_errors(roadmap, tmp_path):
    path = tmp_path / "rm.bin"
    roadmap.save(path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="truncated"):
        vam.Roadmap.load(path)
    path.write_bytes(data[:8] + b"\x01" + data[9:])
    with pytest.raises(ValueError, match="format version 1, this program reads 2"):
        vam.Roadmap.load(path)
    flipped = bytearray(data)
    flipped[-100] ^= 1
    path.write_bytes(bytes(flipped))
    with pytest.raises(ValueError, match="checksum mismatch"):
        vam.Roadmap.load(path)
    with pytest.raises(ValueError, match="switch_cost"):
        roadmap.plan(START, GOAL, switch_cost=-1)
    with pytest.raises(ValueError, match="start"):
        roadmap.plan((100.0, 0.0, 0.0), GOAL)


PEGS = {
    "obstacles": [
        {"circle": {"center": [3.2, 0.9], "radius": 0.25}, "layers": [0, 1]},
        {"circle": {"center": [7.62, 2.32], "radius": 0.25}, "layers": [0, 1]},
        {"circle": {"center": [4.18, 5.44], "radius": 0.25}, "layers": [0, 1]},
    ],
    "link_radius": 0.1,
    "clearance": 0.02,
    "layers": {"proximal": 0, "distal": 1, "platform": 2},
}
# The pegs' scene values, two walls instead of the pegs.
WALLS = dict(PEGS, obstacles=[
    {"polygon": [[4.95, -2.5], [5.05, -2.5], [5.05, 0.0], [4.95, 0.0]], "layers": [0, 1]},
    {"polygon": [[4.95, 0.9], [5.05, 0.9], [5.05, 1.45], [4.95, 1.45]], "layers": [0, 1]},
])
COUNTS = ["obstacles_added", "obstacles_removed", "full", "poses", "poses_checked", "poses_dropped",
          "nodes_dropped", "edges_checked", "motion_edges_dropped", "time_s"]


def assert_consistent(repair):
    assert sorted(repair) == sorted(COUNTS)
    assert repair["poses_dropped"] <= repair["poses_checked"] <= repair["poses"]
    assert repair["poses_dropped"] <= repair["nodes_dropped"] <= 8 * repair["poses_checked"]
    assert repair["motion_edges_dropped"] <= 8 * repair["edges_checked"]
    assert repair["time_s"] >= 0


def test_load_for_another_scene_repairs_and_plans_in_it(roadmap, tmp_path):
    path = tmp_path / "rm.bin"
    roadmap.save(path)
    assert vam.Roadmap.load(path).repair is None
    repaired = vam.Roadmap.load(path, scene=PEGS)
    r = repaired.repair
    assert_consistent(r)
    # The file had no scene: everything re-checked.
    assert r["full"] and r["obstacles_added"] == 3 and r["obstacles_removed"] == 0
    assert r["poses_checked"] == r["poses"] == roadmap.stats["poses"]
    assert r["poses_dropped"] > 0
    assert repaired.stats["poses"] == r["poses"] - r["poses_dropped"]
    assert repaired.stats["nodes"] == roadmap.stats["nodes"] - r["nodes_dropped"]
    assert repaired.stats["repairs"] == roadmap.stats["repairs"] + 1 == 1
    p = repaired.plan(START, GOAL)
    assert p["status"] == "solved"
    assert p["roadmap_repair"] == r
    assert_path_valid(p, scene=PEGS)
    assert "roadmap_repair" not in roadmap.plan(START, GOAL)


def test_load_for_another_obstacle_set_rechecks_only_what_they_touch(tmp_path):
    pegs = vam.Roadmap.build(scene=PEGS, samples=3000, seed=2)
    path = tmp_path / "pegs.bin"
    pegs.save(path)
    assert vam.Roadmap.load(path, scene=PEGS).repair is None
    walls = vam.Roadmap.load(path, scene=WALLS)
    r = walls.repair
    assert_consistent(r)
    assert not r["full"] and r["obstacles_added"] == 2 and r["obstacles_removed"] == 3
    # every pose tested against the added walls alone; some were in their way
    assert r["poses_checked"] == r["poses"]
    assert 0 < r["poses_dropped"] < r["poses"]
    p = walls.plan(START, GOAL)
    assert p["status"] == "solved"
    assert_path_valid(p, scene=WALLS)


def test_the_repair_counts_are_the_cli_plans(cli, tmp_path):
    pegs = vam.Roadmap.build(scene=PEGS, samples=2000, seed=3)
    pegs.save(tmp_path / "pegs.bin")
    (tmp_path / "walls.json").write_text(json.dumps(WALLS))
    run = run_cli(cli, ["plan", "--roadmap", "pegs.bin", "--scene", "walls.json", "--start", "4.2,0.25,10",
                        "--goal", "7.65,3.6,10", "--out", "p.json"], cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    document = json.loads((tmp_path / "p.json").read_text())
    repaired = vam.Roadmap.load(tmp_path / "pegs.bin", scene=str(tmp_path / "walls.json"))
    counts = {k: v for k, v in repaired.repair.items() if k != "time_s"}
    assert counts == {k: v for k, v in document["roadmap_repair"].items() if k != "time_s"}
    assert repaired.plan(START, GOAL)["waypoints"] == document["waypoints"]


def test_a_bad_scene_is_a_value_error_naming_it(roadmap, tmp_path):
    path = tmp_path / "rm.bin"
    roadmap.save(path)
    with pytest.raises(ValueError, match="obstacle 1"):
        vam.Roadmap.load(path, scene={"obstacles": [{"polygon": [[0, 0], [1, 1]]}]})
