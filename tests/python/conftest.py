"""Shared fixtures of the Python tests: the command-line tool of the same build, the data folders."""

import os
import socket
import subprocess

import pytest

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENES_DIR = os.path.join(SOURCE_DIR, "maps", "data", "scenes")


@pytest.fixture(scope="session")
def cli():
    """The slipnav tool of the build whose Python package is tested (CTest sets SLIPNAV_CLI)."""
    path = os.environ.get("SLIPNAV_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.fail("SLIPNAV_CLI must name the slipnav executable of this build")
    return path


@pytest.fixture(scope="module")
def segmented(tmp_path_factory, cli):
    """The embedded cloud's terrain map and occupied space, as `slipnav segment` writes them."""
    d = tmp_path_factory.mktemp("segmented")
    m = d / "two-ramp.json"
    done = run([cli, "segment", os.path.join(SCENES_DIR, "two-ramp.pcd"), "-o", str(m)])
    assert done.returncode == 0, done.stderr
    bt = [f for f in os.listdir(d) if f.endswith(".bt")]
    assert bt, os.listdir(d)
    return str(m), str(d / bt[0])


def run(cmd, **kw):
    """Runs a command; returns the CompletedProcess (text)."""
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def same_files(dir_a, dir_b):
    """The names that differ in content between two folders of costmap files (or that one lacks)."""
    names = sorted(set(os.listdir(dir_a)) | set(os.listdir(dir_b)))
    differ = []
    for n in names:
        pa, pb = os.path.join(dir_a, n), os.path.join(dir_b, n)
        if not (os.path.isfile(pa) and os.path.isfile(pb)):
            differ.append(n)
            continue
        with open(pa, "rb") as fa, open(pb, "rb") as fb:
            if fa.read() != fb.read():
                differ.append(n)
    return names, differ
