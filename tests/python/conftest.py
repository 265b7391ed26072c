"""Shared fixtures of the Python module's tests: the module, the `vam` program, poses."""

import os
import subprocess

import numpy as np
import pytest

import vam  # noqa: F401  (fails the collection at once when the module is missing)


# The planner is optional in the build (VAM_BUILD_PLANNER): so are vam.plan and vam.trajectory.
needs_planner = pytest.mark.skipif(not hasattr(vam, "plan"), reason="the module was built without the planner")


@pytest.fixture(scope="session")
def cli():
    """Path of the `vam` program the module is compared with (ctest sets VAM_CLI)."""
    path = os.environ.get("VAM_CLI")
    if not path:
        pytest.skip("VAM_CLI is not set: run these tests through ctest")
    assert os.path.isfile(path), f"VAM_CLI={path} does not exist"
    return path


def run_cli(cli_path, args, stdin="", cwd=None):
    """Runs `vam ARGS`; returns the CompletedProcess (text mode)."""
    return subprocess.run([cli_path, *args], input=stdin, capture_output=True, text=True, cwd=cwd, timeout=120)


def cli_message(process):
    """The message after "vam: invalid input: " on stderr (status 3 required)."""
    assert process.returncode == 3, process.stderr
    prefix = "vam: invalid input: "
    line = process.stderr.strip().splitlines()[-1]
    assert line.startswith(prefix), line
    return line[len(prefix):]


def random_poses(n, seed):
    """Seeded poses over and around the workspace: most reachable, some not."""
    rng = np.random.default_rng(seed)
    return rng.uniform(0.5, 9.5, n), rng.uniform(-0.5, 8.5, n), rng.uniform(-60.0, 80.0, n)
