"""Mechanism.workspace_tables against `vam workspace --json`, and its maps."""

import json

import numpy as np
import pytest

import vam
from conftest import run_cli


@pytest.fixture(scope="module")
def tables():
    return vam.Mechanism().workspace_tables(grid=80, phi_step_deg=4)


def test_the_tables_equal_the_cli_document(cli, tmp_path, tables):
    p = run_cli(cli, ["workspace", "--grid", "80", "--phi-step", "4", "--json", "ws.json"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    theirs = json.loads((tmp_path / "ws.json").read_text())
    ours = {k: v for k, v in tables.items() if k != "maps"}
    assert ours == theirs
    assert set(ours["table3"]["psi"]) == {"1", "2", "3", "4", "5", "6", "7", "8", "VAM"}


def test_a_geometry_and_index_reach_the_tables(cli, tmp_path):
    geometry = {"drive": "parallelogram"}
    (tmp_path / "g.json").write_text(json.dumps(geometry))
    p = run_cli(cli, ["workspace", "--table", "2", "--grid", "40", "--index", "A", "--length", "6",
                      "--geometry", "g.json", "--json", "ws.json"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    ours = vam.Mechanism(geometry).workspace_tables(grid=40, table="2", index="A", length=6, maps=False)
    assert ours == json.loads((tmp_path / "ws.json").read_text())
    assert "table3" not in ours and ours["settings"]["lengths"]["kappa_A"] == 6


def test_the_table2_map_gives_the_table2_ratios(tables):
    holds = tables["maps"]["table2"]["holds"]
    for criterion, per_mode in holds.items():
        assert per_mode.shape[2] == 8
        union = per_mode.any(axis=2).sum()
        ratios = 100.0 * per_mode.sum(axis=(0, 1)) / union
        expected = [tables["table2"][criterion][str(n)] for n in range(1, 9)]
        np.testing.assert_allclose(ratios, expected, rtol=1e-12)


def test_the_figure_maps_hold_the_discs(tables):
    fig = tables["maps"]["figures"]
    x, y, step = fig["x"], fig["y"], fig["step"]
    assert fig["sweepable"].shape == (len(y), len(x))
    for criterion, shades in fig["shade"].items():
        vam_good = shades["VAM"] == 2
        for label, shade in shades.items():
            assert shade.shape == (len(y), len(x)) and set(np.unique(shade)) <= {0, 1, 2}
            np.testing.assert_array_equal(shade == 0, ~fig["sweepable"])
            assert not (shade == 2)[~vam_good].any() or label == "VAM"
            radius = tables["table3"][criterion][label]
            cx, cy = tables["table3_centres"][criterion][label]
            # Every node strictly inside the reported disc is good (docs/conventions.md section 4).
            gx, gy = np.meshgrid(x, y)
            inside = (gx - cx) ** 2 + (gy - cy) ** 2 < (radius - 1e-9) ** 2
            assert radius > 0 and inside.any()
            assert (shade[inside] == 2).all(), (criterion, label)
    bound = tables["reachability_bound"]["radius"]
    assert all(tables["table3"][c]["VAM"] <= bound + 1e-12 for c in fig["shade"])
