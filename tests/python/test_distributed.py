"""Tiled costmaps and benchmark campaigns on Dask: a LocalCluster, and a real dask-scheduler with
two dask-worker processes on 127.0.0.1, one of them killed mid-run."""

import os
import signal
import sqlite3
import subprocess
import sys

import numpy as np
import pytest

import slipnav
import slipnav.distributed as sd
from conftest import free_port, run, same_files

from distributed import Client, LocalCluster


@pytest.fixture(scope="module")
def local_client():
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_tiles_on_a_local_cluster_equal_one_piece(local_client, segmented):
    map_path, bt = segmented
    terrain = slipnav.load_terrain_map(map_path)
    occ, res = slipnav.read_occupancy_bt(bt)
    whole = slipnav.Evaluator(terrain, occupancy=occ, occupancy_resolution_m=res).costmap(0.1, 4)
    tiled = sd.tiled_costmap(local_client, terrain, resolution_m=0.1, headings=4, occupancy=occ,
                             occupancy_resolution_m=res, tile_m=1.3, progress=False)
    np.testing.assert_array_equal(tiled.isg, whole.isg)
    np.testing.assert_array_equal(tiled.worst, whole.worst)
    assert tiled.verdicts == whole.verdicts
    assert tuple(tiled.origin_xy) == tuple(whole.origin_xy)


def costmap_cli(cli, map_path, bt, out, extra=()):
    done = run([cli, "costmap", "--map", map_path, "--octomap", bt, "--resolution", "0.05", "--headings", "8",
                "-o", str(out), *extra])
    assert done.returncode == 0, done.stderr
    return done


def distributed_cmd(map_path, bt, out, *extra):
    return [sys.executable, "-m", "slipnav.distributed", "costmap", "--map", map_path, "--octomap", bt,
            "--resolution", "0.05", "--headings", "8", "-o", str(out), *extra]


def test_command_on_a_local_cluster_writes_the_cli_files(cli, tmp_path, segmented):
    map_path, bt = segmented
    costmap_cli(cli, map_path, bt, tmp_path / "cli")
    done = run(distributed_cmd(map_path, bt, tmp_path / "dask", "--workers", "2", "--tile", "2"))
    assert done.returncode == 0, done.stderr
    names, differ = same_files(tmp_path / "cli", tmp_path / "dask")
    assert len(names) == 2 * 10 + 2 and not differ
    assert "tiles: " in done.stderr  # the progress


def test_command_errors(tmp_path):
    done = run([sys.executable, "-m", "slipnav.distributed", "costmap", "--map", str(tmp_path / "missing.json")])
    assert done.returncode == 2 and "missing.json" in done.stderr
    done = run([sys.executable, "-m", "slipnav.distributed", "costmap", "--threshold", "2"])
    assert done.returncode == 2 and "--threshold 2.0: must be in [0, 1]" in done.stderr


class RealCluster:
    """A dask-scheduler and two dask-worker processes (no nanny: a killed worker stays dead)."""

    def __init__(self, tmp_path):
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
        bindir = os.path.dirname(sys.executable)
        scheduler = os.path.join(bindir, "dask-scheduler")
        worker = os.path.join(bindir, "dask-worker")
        self.log = open(tmp_path / "cluster.log", "w")
        self.scheduler = subprocess.Popen([scheduler, "--host", "127.0.0.1", "--port", str(self.port),
                                           "--dashboard-address", ":0", "--no-dashboard"],
                                          env=env, stdout=self.log, stderr=subprocess.STDOUT)
        self.workers = [subprocess.Popen([worker, self.address, "--nthreads", "1", "--no-nanny",
                                          "--no-dashboard", "--host", "127.0.0.1"],
                                         env=env, stdout=self.log, stderr=subprocess.STDOUT)
                        for _ in range(2)]
        with Client(self.address, timeout=60) as c:
            c.wait_for_workers(2, timeout=60)

    def stop(self):
        for p in self.workers + [self.scheduler]:
            if p.poll() is None:
                p.terminate()
        for p in self.workers + [self.scheduler]:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self.log.close()


@pytest.fixture
def real_cluster(tmp_path):
    c = RealCluster(tmp_path)
    yield c
    c.stop()


def test_real_cluster_survives_a_killed_worker(cli, tmp_path, segmented, real_cluster):
    map_path, bt = segmented
    costmap_cli(cli, map_path, bt, tmp_path / "cli")
    # Small tiles, so that the run is still going when a worker is killed.
    proc = subprocess.Popen(distributed_cmd(map_path, bt, tmp_path / "dask", "--scheduler", real_cluster.address,
                                            "--tile", "0.6"),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seen = []
    while not (seen and seen[-1].startswith("tiles: ")):  # the first tile is done
        seen.append(proc.stderr.readline())
        assert seen[-1], "".join(seen)  # not the end of the output
    done, total = seen[-1].split()[1].rstrip(",").split("/")
    assert int(done) < int(total) / 4, seen[-1]  # early in the run
    victim = real_cluster.workers[0]
    victim.send_signal(signal.SIGKILL)
    victim.wait(timeout=10)
    out, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, "".join(seen) + err
    last = [line for line in err.splitlines() if line.startswith("tiles: ")][-1]
    done, total = last.split()[1].rstrip(",").split("/")
    assert done == total and int(total) > 20
    names, differ = same_files(tmp_path / "cli", tmp_path / "dask")
    assert len(names) == 2 * 10 + 2 and not differ
    assert real_cluster.workers[1].poll() is None  # the other worker finished the job
    with open(tmp_path / "cluster.log") as f:
        assert "Remove worker" in f.read()  # the scheduler saw the worker go


def test_benchmark_campaign_into_one_database(cli, tmp_path, real_cluster):
    db = tmp_path / "campaign.db"
    done = run([sys.executable, "-m", "slipnav.distributed", "benchmark", "--scheduler", real_cluster.address,
                "--scenes", "ramp_12deg", "tab4_A_mu1", "--planners", "RRTConnect", "PRMstar", "--seeds", "1", "2",
                "--runs", "1", "--time", "0.3", "-o", str(db)])
    assert done.returncode == 0, done.stderr
    con = sqlite3.connect(str(db))
    experiments = con.execute("SELECT name, seed FROM experiments").fetchall()
    assert len(experiments) == 8  # 2 scenes x 2 planners x 2 seeds, one log each
    assert sorted({int(s) for _, s in experiments}) == [1, 2]  # OMPL logs each task's seed
    assert sorted({n for n, _ in experiments}) == ["ramp_12deg", "tab4_A_mu1"]
    planners = {row[0] for row in con.execute("SELECT name FROM plannerConfigs")}
    assert planners == {"geometric_RRTConnect", "geometric_PRMstar"}
    runs = con.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    assert runs == 8
    con.close()
