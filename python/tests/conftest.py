"""Shared fixtures: the build tree's program and the source tree's inputs (set by ctest:
SKISKILL_EXE, SKISKILL_SOURCE; PYTHONPATH reaches the build tree's module)."""
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def exe():
    return os.environ["SKISKILL_EXE"]


@pytest.fixture(scope="session")
def source():
    return pathlib.Path(os.environ["SKISKILL_SOURCE"])


@pytest.fixture(scope="session")
def rendered(exe, source, tmp_path_factory):
    """jerk0 (3 s at 30 fps, 91 frames) rendered by the program (frames, truth.csv, velocity.csv): the folder."""
    out = tmp_path_factory.mktemp("render") / "jerk0"
    subprocess.run([exe, "render", str(source / "scenarios/knobs/smoothness/jerk0.yaml"), "--out",
                    str(out), "--backend", "osmesa", "--no-ground-truth", "--quiet"],
                   check=True)
    return out
