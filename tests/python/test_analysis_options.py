"""The options of `vam indices` and `vam workspace` are entries of the option table, as
those of `vam plan` are (test_option_parity.py): each the table gives the program is a
flag of the command with the table's default, each it gives Python is a keyword of
mech.indices / mech.workspace_tables, and a front end that lacks one says why."""

import re

import pytest

import vam
from conftest import run_cli

PYTHON_FUNCTIONS = {"indices": vam.Mechanism.indices, "workspace": vam.Mechanism.workspace_tables}


@pytest.mark.parametrize("command", ["indices", "workspace"])
def test_every_option_of_the_command_is_in_the_table_and_its_front_ends(cli, command):
    options = vam.options(command)
    assert options, command
    help_text = run_cli(cli, [command, "--help"]).stdout
    signature = PYTHON_FUNCTIONS[command].__doc__.splitlines()[0]
    flags_in_help = set(re.findall(r"^\s+(--[a-z-]+)", help_text, flags=re.M))
    for o in options:
        if set(o["front_ends"]) != {"cli", "python", "server"}:
            assert o["only_some"], f"{command} {o['key']}: missing from a front end without a reason"
        if "cli" in o["front_ends"]:
            assert o["flag"] in flags_in_help, (command, o["flag"])
            if o["default"] is not None:
                assert re.search(rf"{re.escape(o['flag'])} \S+={re.escape(o['default'])}(?=\s|$)", help_text), \
                    (command, o["flag"], o["default"])
        if "python" in o["front_ends"]:
            assert re.search(rf"\b{o['key']}\b", signature), (command, o["key"], signature)
    # Every flag the program shows (but --help) is the table's.
    table_flags = {o["flag"] for o in options if "cli" in o["front_ends"]}
    assert flags_in_help - {"--help"} == table_flags, command


def test_the_process_wrench_is_refused_in_the_tables_words(cli, tmp_path):
    option = [o for o in vam.options("indices") if o["key"] == "process_wrench"][0]
    assert option["type"] == "triple" and option["max"] == 1e9
    process = run_cli(cli, ["indices", "--process-wrench", "0,2e9,0"], stdin="x,y,phi_deg,mode\n5,2.9,0,1\n",
                      cwd=tmp_path)
    assert process.returncode == 3
    assert "--process-wrench FY: above the bound 1000000000" in process.stderr
