"""`cmake --install` puts the module where the interpreter imports it from."""

import os
import pathlib
import subprocess
import sys

import pytest


def test_the_installed_module_imports_and_works(tmp_path):
    build, cmake, subdir = (os.environ.get(k) for k in ("VAM_BINARY_DIR", "VAM_CMAKE", "VAM_PYTHON_INSTALL_DIR"))
    if not (build and cmake and subdir):
        pytest.skip("run through ctest (VAM_BINARY_DIR, VAM_CMAKE, VAM_PYTHON_INSTALL_DIR)")
    prefix = tmp_path / "prefix"
    p = subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", str(prefix)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    site = prefix / subdir
    assert list(site.glob("vam*.so")), list(prefix.rglob("*"))
    code = "import vam; print(vam.__file__); print(int(vam.Mechanism().indices(5, 2.9, 10)['valid'].sum()))"
    env = dict(os.environ, PYTHONPATH=str(site))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 0, p.stderr
    where, valid = p.stdout.split()
    assert pathlib.Path(where).parent == site and valid == "8"
