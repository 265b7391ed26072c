"""vam.Roadmap: build, save, load, plan from several threads; damaged files name their cause."""

import threading

import pytest

import vam
from conftest import needs_planner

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
    path.write_bytes(data[:8] + b"\x02" + data[9:])
    with pytest.raises(ValueError, match="format version 2, this program reads 1"):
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
