"""The three front ends (the vam program, this module, vam serve) take the options of
the option table alike: each option of `plan` that the table gives to a front end exists
there with the table's default, and a value outside its bounds or of the wrong shape is
refused by all three with the same message (the option named as each spells it); an
option the table keeps from a front end says why, and that front end refuses it."""

import json
import http.client
import os
import re
import subprocess
import time

import pytest

import vam
from conftest import cli_message, needs_planner, run_cli

pytestmark = needs_planner

START, GOAL = (4.2, 0.25, 10.0), (7.65, 3.6, 10.0)
BUDGET = {"iterations": 10}


def plan_options():
    return [o for o in vam.options("plan")]


def bad_values(option):
    """Values outside the option's bounds or of the wrong shape, as (Python value, CLI text)."""
    t, lo, hi = option["type"], option["min"], option["max"]
    out = []
    if t in ("real", "integer"):
        if hi is not None:
            v = hi * 10 if hi > 0 else hi + 10
            v = int(v) if t == "integer" else v
            out.append((v, repr(v)))
        if lo is not None and not option["zero_ok"]:
            v = lo if option["min_exclusive"] else (lo - 1 if t == "integer" else lo - abs(lo) * 0.5 - 0.5)
            v = int(v) if t == "integer" else v
            out.append((v, repr(v)))
        if t == "integer":
            out.append((2.5, "2.5"))
    elif t == "joints":
        # One number (every joint), as a real option; or three, each with the bounds.
        if hi is not None:
            out.append((hi * 10, repr(hi * 10)))
            out.append(([lo if lo is not None else 1.0, hi * 10, hi], f"{lo!r},{hi * 10!r},{hi!r}"))
        if lo is not None and not option["zero_ok"]:
            out.append((lo - abs(lo) * 0.5 - 0.5, repr(lo - abs(lo) * 0.5 - 0.5)))
        out.append(([1.0, 2.0], "1.0,2.0"))
    elif t in ("pose", "triple"):
        out.append(([1.0, 2.0], "1.0,2.0"))
        if t == "triple" and hi is not None:
            out.append(([0.0, hi * 10, 0.0], f"0.0,{hi * 10!r},0.0"))
    elif t == "modes":
        out.append(([1, 9], "1,9"))
    elif t == "choice":
        out.append(("nonsense", "nonsense"))
    return out


def cli_text(value):
    if isinstance(value, (list, tuple)):
        return ",".join(repr(v) for v in value)
    return repr(value)


def python_message(kwargs):
    with pytest.raises(ValueError) as error:
        vam.plan(START, GOAL, **{**BUDGET, **kwargs})
    return str(error.value)


@pytest.fixture(scope="module")
def server(cli):
    """`vam serve` on a free port of the loopback address; None when built without it."""
    if run_cli(cli, ["serve", "--help"]).returncode != 0:
        pytest.skip("the program was built without vam serve")
    process = subprocess.Popen([cli, "serve", "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        url = process.stdout.readline().strip()
        host_port = url.split("//", 1)[1].rstrip("/")
        host, port = host_port.rsplit(":", 1)
        yield host, int(port)
    finally:
        process.terminate()
        process.wait(timeout=10)


def server_answer(server, body):
    host, port = server
    connection = http.client.HTTPConnection(host, port, timeout=60)
    connection.request("POST", "/api/plan", json.dumps(body), {"Content-Type": "application/json"})
    response = connection.getresponse()
    doc = json.loads(response.read())
    connection.close()
    return response.status, doc


def as_cli(message, option):
    """A Python-spelled message in the program's spelling: the option's name at the start."""
    key, flag = option["key"], option["flag"]
    assert message.startswith(key), message
    rest = message[len(key):]
    if rest.startswith("["):  # a component: start[1] -> --start Y, max_joint_velocity[1] -> ... Q2
        index = int(rest[1])
        names = {"pose": ("X", "Y", "PHI"), "joints": ("Q1", "Q2", "Q3")}.get(option["type"], ("FX", "FY", "MZ"))
        return f"{flag} {names[index]}" + rest[3:]
    return flag + rest


def test_every_option_of_the_table_is_declared_with_a_reason_where_a_front_end_lacks_it():
    options = plan_options()
    assert len(options) > 30
    for o in options:
        assert o["key"] and o["flag"].startswith("--") and o["help"], o
        if set(o["front_ends"]) != {"cli", "python", "server"}:
            assert o["only_some"], f"{o['key']} is missing from a front end without a reason"


def test_the_cli_and_python_show_the_tables_defaults(cli):
    help_text = run_cli(cli, ["plan", "--help"]).stdout
    doc = vam.plan.__doc__
    for o in plan_options():
        if "cli" in o["front_ends"]:
            assert o["flag"] in help_text, o["flag"]
            if o["default"] is not None:
                assert re.search(rf"{re.escape(o['flag'])} \S+={re.escape(o['default'])}\b", help_text), \
                    f"{o['flag']} default {o['default']}"
        if "python" in o["front_ends"] and o["key"] not in ("start", "goal"):
            shown = o["key"] + ("=" + o["default"] if o["default"] is not None else "")
            assert f"    {shown}" in doc, shown


def test_bad_values_are_refused_alike_by_every_front_end_that_takes_the_option(cli, server, tmp_path):
    compared = 0
    for o in plan_options():
        if o["key"] in ("start", "goal"):
            continue
        for value, _ in bad_values(o):
            kwargs = {o["key"]: value}
            # The value itself is shown as each front end's caller wrote it (text, JSON):
            # what comes before it is the same.
            message = python_message(kwargs).split(", got ")[0]
            if "cli" in o["front_ends"]:
                budget = [] if o["key"] == "iterations" else ["--iterations", "10"]
                process = run_cli(cli, ["plan", "--start", cli_text(START), "--goal", cli_text(GOAL), *budget,
                                        o["flag"], cli_text(value)], cwd=tmp_path)
                assert cli_message(process).split(", got ")[0] == as_cli(message, o), (o["key"], value)
                assert not any(p.name.endswith(".json") for p in tmp_path.iterdir()), "nothing is written on status 3"
            if "server" in o["front_ends"]:
                status, doc = server_answer(server, {"start": list(START), "goal": list(GOAL), **BUDGET, **kwargs})
                assert status == 400 and doc["error"].split(", got ")[0] == message, (o["key"], value, doc)
            compared += 1
    assert compared >= 25


def test_each_front_end_refuses_the_options_the_table_keeps_from_it(cli, server, tmp_path):
    for o in plan_options():
        value = {"text": "x.json", "document": "x.json", "flag": True, "poses": [[1, 2, 3], [4, 5, 6]]}.get(o["type"], 1)
        if "python" not in o["front_ends"]:
            with pytest.raises(ValueError, match=rf"^{o['key']}: unknown key"):
                vam.plan(START, GOAL, **{**BUDGET, o["key"]: value})
        if "server" not in o["front_ends"]:
            status, doc = server_answer(server, {"start": list(START), "goal": list(GOAL), **BUDGET, o["key"]: value})
            assert status == 400 and doc["error"] == f"{o['key']}: unknown key", (o["key"], doc)
    # The program refuses a flag it does not have (CLI11's own message).
    process = run_cli(cli, ["plan", "--max-plan-time", "3"], cwd=tmp_path)
    assert process.returncode == 3


def test_the_same_request_gives_the_same_plan_in_every_front_end(cli, server, tmp_path):
    options = {"seed": 4, "switch_cost": 2.5, "iterations": 400, "start_mode": 4}
    from_python = vam.plan(START, GOAL, **options)
    args = ["plan", "--start", cli_text(START), "--goal", cli_text(GOAL), "--out", "p.json"]
    for key, value in options.items():
        args += [vam.options("plan")[[o["key"] for o in vam.options("plan")].index(key)]["flag"], str(value)]
    assert run_cli(cli, args, cwd=tmp_path).returncode == 0
    from_cli = json.loads((tmp_path / "p.json").read_text())
    status, from_server = server_answer(server, {"start": list(START), "goal": list(GOAL), **options})
    assert status == 200
    for doc in (from_cli, from_server):
        assert doc["waypoints"] == from_python["waypoints"]
        assert doc["cost"] == from_python["cost"] and doc["switch_cost"] == 2.5
