"""vam.actuating_modes(): the paper's Table 1 (the joint each leg drives in each
actuating mode), compared with the table as the paper prints it, and each mode's
colour with vam.mode_colours."""

import json

import vam

# The paper's Table 1, "active angles" column, row by row.
TABLE_1 = [
    ("alpha1", "alpha2", "alpha3"),
    ("alpha1", "alpha2", "delta3"),
    ("alpha1", "delta2", "alpha3"),
    ("delta1", "alpha2", "alpha3"),
    ("alpha1", "delta2", "delta3"),
    ("delta1", "delta2", "alpha3"),
    ("delta1", "alpha2", "delta3"),
    ("delta1", "delta2", "delta3"),
]


def test_actuating_modes_are_table_1():
    modes = vam.actuating_modes()
    assert [m["mode"] for m in modes] == list(range(1, 9))
    for m, row in zip(modes, TABLE_1):
        assert m["drives"] == [angle[:-1] for angle in row], m
        assert m["active_joints"] == "(" + ", ".join(row) + ")", m


def test_actuating_modes_colours_and_json():
    modes = vam.actuating_modes()
    assert [m["colour"] for m in modes] == list(vam.mode_colours)
    assert len({m["colour"] for m in modes}) == 8
    # Plain data: a fresh list each call, and JSON as it is.
    assert json.loads(json.dumps(modes)) == modes
    modes[0]["drives"].append("x")
    assert vam.actuating_modes()[0]["drives"] == ["alpha", "alpha", "alpha"]
