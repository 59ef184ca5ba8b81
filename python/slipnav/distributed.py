"""Costmaps of maps larger than one machine, and benchmark campaigns, on a Dask cluster.

Two jobs (docs/python.md, "Past one machine"):

``costmap``
    The map's costmap grid (the one ``slipnav costmap`` covers the map with) is cut into square
    tiles of cells. Each tile is sent with the part of the terrain map and of the occupied space
    that its cells can see: every surface within the robot's reach (``Evaluator.reach_xy_m``: the
    wheels with their edge snap, the end effector, the body box) of the tile, with the whole map's
    bounds. Each cell's verdicts are therefore those of the whole map, and the assembled map_server
    files and raw layers are byte for byte those of the single-process ``slipnav costmap``. A tile
    whose worker dies is recomputed by Dask on another worker.

``benchmark``
    Scenes × planners × seeds as tasks; each task runs ``slipnav benchmark`` for one planner with
    OMPL seeded (OMPL's seed is process-wide, so each task is a process of its own) and returns
    its OMPL log; the logs are read into one database by OMPL's ``ompl_benchmark_statistics``.

A ``distributed.LocalCluster`` of ``--workers`` processes by default, or ``--scheduler
tcp://HOST:PORT`` for a running cluster (whose workers import this package).

    python3 -m slipnav.distributed costmap --map terrain.json --tile 10 -o costmap/
    python3 -m slipnav.distributed benchmark --scenes two_ramps ramp_12deg --seeds 1 2 3 -o campaign.db
"""

import argparse
import contextlib
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

import slipnav

try:
    from slipnav import _paths
except ImportError:  # a package without the file CMake writes
    _paths = None


# ---------------------------------------------------------------------------------------------
# Tiled costmaps


class CostmapJob:
    """What every tile of one costmap shares: the robot, the model and the grid (plain data)."""

    def __init__(self, robot_yaml, threshold, delta_model, contact_set, edge_snap_m, headings, grid, map_bounds,
                 occupancy_resolution_m):
        self.robot_yaml = robot_yaml
        self.threshold = threshold
        self.delta_model = delta_model
        self.contact_set = contact_set
        self.edge_snap_m = edge_snap_m
        self.headings = headings
        self.grid = grid  # (origin_x, origin_y, resolution_m, width, height)
        self.map_bounds = map_bounds  # ((min_x, min_y), (max_x, max_y))
        self.occupancy_resolution_m = occupancy_resolution_m

    def evaluator(self, tile_map, occupancy):
        return slipnav.Evaluator(tile_map, slipnav.Robot.from_yaml(self.robot_yaml), threshold=self.threshold,
                                 delta_model=self.delta_model, contact_set=self.contact_set,
                                 occupancy=occupancy, occupancy_resolution_m=self.occupancy_resolution_m,
                                 edge_snap_m=self.edge_snap_m, map_bounds=self.map_bounds)


def compute_tile(job, window, tile_json, occupancy):
    """One tile: (window, isg (headings, rows, cols), worst (rows, cols), verdict counts).

    The tile's map comes as its JSON text and is read here, in the worker's compute thread: a
    TerrainMap argument would be unpickled by the worker between tasks, serially with them."""
    ox, oy, res, width, height = job.grid
    grid = slipnav.CostmapGrid((ox, oy), res, width, height)
    row0, col0, rows, cols = window
    tile_map = slipnav.TerrainMap.from_json(tile_json)
    cm = job.evaluator(tile_map, occupancy).costmap_window(job.headings, grid, row0, col0, rows, cols)
    return window, cm.isg, cm.worst, cm.verdicts


def tile_windows(width, height, tile_cells):
    """Windows (row0, col0, rows, cols) of at most `tile_cells` a side covering the grid, as even as
    the grid allows (so that no worker is left with a sliver at the end)."""
    def split(n):
        parts = max(1, -(-n // tile_cells))
        edges = [round(k * n / parts) for k in range(parts + 1)]
        return [(edges[k], edges[k + 1] - edges[k]) for k in range(parts)]
    return [(r, c, rows, cols) for r, rows in split(height) for c, cols in split(width)]


def tile_inputs(terrain, occupancy, occupancy_resolution_m, grid, window, halo_m):
    """The part of the map (as JSON text: the client never builds the tile's index) and of the
    occupied space that the cells of `window` can see."""
    ox, oy, res = grid[0], grid[1], grid[2]
    row0, col0, rows, cols = window
    # Cell centres of the window, widened by the reach and one cell for rounding.
    lo = np.array([ox + (col0 + 0.5) * res, oy + (row0 + 0.5) * res]) - (halo_m + res)
    hi = np.array([ox + (col0 + cols - 0.5) * res, oy + (row0 + rows - 0.5) * res]) + (halo_m + res)
    tile_json = terrain.crop_json(lo, hi)
    tile_occ = None
    if occupancy is not None:
        # An occupied cell can overlap the box when its point is within a cell of it.
        pad = 2.0 * occupancy_resolution_m
        inside = np.all((occupancy[:, :2] >= lo - pad) & (occupancy[:, :2] <= hi + pad), axis=1)
        tile_occ = occupancy[inside]
    return tile_json, tile_occ


class Progress:
    """A progress bar on stderr (a line per tenth when stderr is not a terminal)."""

    def __init__(self, total, label):
        self.total, self.label, self.done, self.start = total, label, 0, time.monotonic()
        self.tty = sys.stderr.isatty()
        self.last_tenth = -1

    def step(self):
        self.done += 1
        frac = self.done / self.total if self.total else 1.0
        elapsed = time.monotonic() - self.start
        if self.tty:
            bar = "#" * int(30 * frac)
            sys.stderr.write(f"\r{self.label} [{bar:<30}] {self.done}/{self.total} {elapsed:6.1f} s")
            if self.done == self.total:
                sys.stderr.write("\n")
        elif int(10 * frac) > self.last_tenth or self.done == self.total:
            self.last_tenth = int(10 * frac)
            sys.stderr.write(f"{self.label}: {self.done}/{self.total} done, {elapsed:.1f} s\n")
        sys.stderr.flush()


def tiled_costmap(client, terrain, robot=None, *, resolution_m=0.05, headings=16, threshold=0.2,
                  delta_model="rules", contact_set=False, edge_snap_m=0.05, occupancy=None,
                  occupancy_resolution_m=0.05, tile_m=10.0, progress=True):
    """The costmap of `terrain` computed tile by tile on a Dask `client`: a slipnav.Costmap equal,
    cell for cell and bit for bit, to ``Evaluator(terrain, ...).costmap(resolution_m, headings)``.

    occupancy: (N, 3) occupied points for body collision, or None for none.
    """
    robot = robot or slipnav.Robot()
    g = slipnav.costmap_grid(terrain, resolution_m)
    # The reach depends on the robot, the snap and whether there is a body box, not on the map.
    probe_occ = None if occupancy is None else np.asarray(occupancy, dtype=float)[:1]
    halo_m = slipnav.Evaluator(terrain, robot, edge_snap_m=edge_snap_m, occupancy=probe_occ,
                               occupancy_resolution_m=occupancy_resolution_m).reach_xy_m
    job = CostmapJob(robot.to_yaml(), threshold, delta_model, contact_set, edge_snap_m, headings,
                     (g.origin_xy[0], g.origin_xy[1], g.resolution_m, g.width, g.height),
                     (tuple(terrain.min_xy), tuple(terrain.max_xy)), occupancy_resolution_m)
    occ = None if occupancy is None else np.asarray(occupancy, dtype=float)
    tile_cells = max(1, int(round(tile_m / resolution_m)))
    windows = tile_windows(g.width, g.height, tile_cells)
    [job_future] = client.scatter([job], broadcast=True)
    tiles = [tile_inputs(terrain, occ, occupancy_resolution_m, job.grid, w, halo_m) for w in windows]
    # The costliest tiles first (the size of a tile's map stands for its cost), so that the last
    # tiles to run are cheap ones and the workers finish together.
    order = sorted(range(len(windows)), key=lambda i: -len(tiles[i][0]))
    futures = []
    for rank, i in enumerate(order):
        tile_json, tile_occ = tiles[i]
        futures.append(client.submit(compute_tile, job_future, windows[i], tile_json, tile_occ,
                                     key=f"slipnav-tile-{i}-{windows[i]}", pure=False, priority=len(order) - rank))
    return assemble(futures, g, headings, Progress(len(windows), "tiles") if progress else None,
                    frame_origin_m=tuple(terrain.frame_origin_m))


def assemble(futures, grid, headings, progress, frame_origin_m=(0.0, 0.0, 0.0)):
    """The whole costmap from its tiles, as they complete."""
    from distributed import as_completed

    isg = np.full((headings, grid.height, grid.width), np.nan, dtype=np.float32)
    worst = np.full((grid.height, grid.width), np.nan, dtype=np.float32)
    verdicts = dict.fromkeys(slipnav.REJECTIONS, 0)
    for future in as_completed(futures):
        (row0, col0, rows, cols), tile_isg, tile_worst, tile_verdicts = future.result()
        isg[:, row0:row0 + rows, col0:col0 + cols] = tile_isg
        worst[row0:row0 + rows, col0:col0 + cols] = tile_worst
        for k, v in tile_verdicts.items():
            verdicts[k] += v
        future.release()
        if progress:
            progress.step()
    return slipnav.Costmap(tuple(grid.origin_xy), grid.resolution_m, isg, worst, verdicts, frame_origin_m)


def summary(cm, threshold):
    """The figures `slipnav costmap` prints."""
    worst = cm.worst
    unknown = int(np.count_nonzero(~np.isfinite(worst)))
    lethal = int(np.count_nonzero(np.isfinite(worst) & (worst < threshold)))
    counts = " ".join(f"{'accepted' if k == 'valid' else k} {v};" for k, v in cm.verdicts.items() if v > 0)
    return (f"{cm.width} x {cm.height} cells of {cm.resolution_m:.3f} m, {cm.headings} headings: {unknown} unknown "
            f"(no ground), {lethal} lethal in the worst case (Isg < {threshold:.2f})\nstates by verdict: {counts}")


# ---------------------------------------------------------------------------------------------
# Benchmark campaigns


def cli_path():
    """The slipnav command-line tool: $SLIPNAV_CLI, this package's build tree or prefix, or PATH."""
    for candidate in (os.environ.get("SLIPNAV_CLI"), getattr(_paths, "CLI", None), shutil.which("slipnav")):
        if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    raise RuntimeError("the slipnav command-line tool is not found: set SLIPNAV_CLI")


def run_benchmark_task(scene, planner, seed, runs, time_s, map_json=None, start=None, goal=None, model_args=()):
    """One task of a campaign: `slipnav benchmark` for one scene, planner and seed. Returns
    (log file name, log text)."""
    with tempfile.TemporaryDirectory(prefix="slipnav-bench-") as tmp:
        cmd = [cli_path(), "benchmark", "--planners", planner, "--seed", str(seed), "--runs", str(runs),
               "--time", str(time_s), "-o", tmp, *model_args]
        if map_json is not None:
            map_path = os.path.join(tmp, scene + ".json")
            with open(map_path, "w") as f:
                f.write(map_json)
            cmd += ["--map", map_path, "--start", start, "--goal", goal]
        else:
            cmd += ["--scenes", scene]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"slipnav benchmark ({scene}, {planner}, seed {seed}): {done.stderr.strip()}")
        with open(os.path.join(tmp, scene + ".log")) as f:
            return f"{scene}-{planner}-seed{seed}.log", f.read()


def run_campaign(client, scenes, planners, seeds, *, runs=1, time_s=1.0, logs_dir, database, map_path=None,
                 start=None, goal=None, model_args=(), progress=True):
    """Every (scene, planner, seed) as a task; the logs in `logs_dir`, read into `database` by
    ompl_benchmark_statistics. Returns the log paths."""
    statistics = shutil.which("ompl_benchmark_statistics")
    if statistics is None:
        raise RuntimeError("ompl_benchmark_statistics not found (Debian package ompl-demos)")
    map_json = None
    if map_path is not None:
        with open(map_path) as f:
            map_json = f.read()
        scenes = [os.path.splitext(os.path.basename(map_path))[0]]
    from distributed import as_completed

    futures = [client.submit(run_benchmark_task, s, p, seed, runs, time_s, map_json, start, goal, tuple(model_args),
                             pure=False)
               for s in scenes for p in planners for seed in seeds]
    os.makedirs(logs_dir, exist_ok=True)
    bar = Progress(len(futures), "benchmark runs") if progress else None
    logs = []
    for future in as_completed(futures):
        name, text = future.result()
        path = os.path.join(logs_dir, name)
        with open(path, "w") as f:
            f.write(text)
        logs.append(path)
        if bar:
            bar.step()
    logs.sort()
    if os.path.exists(database):
        os.remove(database)
    done = subprocess.run([statistics, *logs, "-d", database], capture_output=True, text=True)
    if done.returncode != 0 or not os.path.exists(database):
        raise RuntimeError(f"ompl_benchmark_statistics: {done.stderr.strip() or done.stdout.strip()}")
    return logs


# ---------------------------------------------------------------------------------------------
# Command line


def configure_dask():
    """Dask settings for slipnav's tasks, before a LocalCluster starts. Dask's nannies start workers
    with MALLOC_TRIM_THRESHOLD_=65536, which makes glibc give memory back on nearly every free: the
    pose evaluations, which allocate and free small results by the million, then ran 1.5x slower in
    a worker than in one process. slipnav's workers keep glibc's own threshold."""
    import dask

    environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    environ.pop("MALLOC_TRIM_THRESHOLD_", None)
    # Housekeeping at a slower pace: the workers' statistical profiler (a sample every 10 ms, sent
    # to the scheduler each second), the event loops' health ticks (every 20 ms) and the system
    # monitor (every 0.5 s) took 0.2 s of CPU in 4 idle seconds of a LocalCluster's client process
    # (0.07 s with these settings): CPU taken from the tiles where every core computes.
    dask.config.set({"distributed.nanny.pre-spawn-environ": environ, "distributed.worker.profile.enabled": False,
                     "distributed.admin.tick.interval": "500ms", "distributed.admin.system-monitor.interval": "2s"})


@contextlib.contextmanager
def connect(args):
    """A client of --scheduler, or of a LocalCluster of --workers processes (one thread each),
    closed (with the cluster) on leaving."""
    from distributed import Client, LocalCluster

    if args.scheduler:
        with Client(args.scheduler) as client:
            yield client
        return
    configure_dask()
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            yield client


def load_terrain(args):
    """The terrain map and the occupied points (or None) of the costmap command's options."""
    occupancy, occ_res = None, 0.05
    if args.map and args.cloud:
        raise ValueError("give --map or --cloud, not both")
    if args.map:
        terrain = slipnav.load_terrain_map(args.map)
    elif args.cloud:
        points = slipnav.read_cloud(args.cloud, topic=args.topic or "")
        seg = slipnav.segment(points, up=args.up or "", config_path=args.config or "")
        terrain = seg.map
        occupancy, occ_res = seg.occupancy, seg.occupancy_resolution_m
    else:
        raise ValueError("give --map FILE or --cloud FILE")
    if args.octomap:
        occupancy, occ_res = slipnav.read_occupancy_bt(args.octomap)
    if args.no_collision:
        occupancy = None
    return terrain, occupancy, occ_res


def costmap_command(args):
    if not 0.0 <= args.threshold <= 1.0:
        raise ValueError(f"--threshold {args.threshold}: must be in [0, 1]")
    if not args.tile > 0.0:
        raise ValueError(f"--tile {args.tile}: must be > 0")
    robot = slipnav.load_robot(args.robot) if args.robot else slipnav.Robot()
    terrain, occupancy, occ_res = load_terrain(args)
    with connect(args) as client:
        start = time.monotonic()
        cm = tiled_costmap(client, terrain, robot, resolution_m=args.resolution, headings=args.headings,
                           threshold=args.threshold, delta_model=args.delta, contact_set=args.contact_set,
                           occupancy=occupancy, occupancy_resolution_m=occ_res, tile_m=args.tile)
        elapsed = time.monotonic() - start
    slipnav.write_costmap_files(cm, args.threshold, args.output)
    print(summary(cm, args.threshold))
    print(f"wrote {args.output}/worst.{{pgm,yaml}}, worst_trinary.{{pgm,yaml}}, heading_00..{cm.headings - 1:02d}.{{pgm,yaml}}, "
          f"layers.{{f32,json}} ({elapsed:.1f} s on the cluster)")


def benchmark_command(args):
    model_args = ["--delta", args.delta] + (["--contact-set"] if args.contact_set else [])
    with connect(args) as client:
        logs = run_campaign(client, args.scenes, args.planners, args.seeds, runs=args.runs, time_s=args.time,
                            logs_dir=args.logs or os.path.splitext(args.output)[0] + "_logs", database=args.output,
                            map_path=args.map, start=args.start, goal=args.goal, model_args=model_args)
    print(f"{len(logs)} benchmark logs read into {args.output} (ompl_benchmark_statistics; Planner Arena reads it)")


def parser():
    p = argparse.ArgumentParser(prog="python3 -m slipnav.distributed",
                                description="slipnav costmaps and benchmark campaigns on a Dask cluster")
    sub = p.add_subparsers(dest="command", required=True)

    def cluster_options(c):
        c.add_argument("--scheduler", help="tcp://HOST:PORT of a running Dask scheduler (default: a LocalCluster)")
        c.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                       help="worker processes of the LocalCluster (default: the cores)")
        c.add_argument("--delta", choices=["rules", "mechanics"], default="rules", help="the slip model's delta")
        c.add_argument("--contact-set", action="store_true", help="the contact-set margin where the paper's cases end")

    c = sub.add_parser("costmap", help="a costmap computed tile by tile, identical to `slipnav costmap`")
    c.add_argument("--map", help="terrain map JSON (slipnav segment)")
    c.add_argument("--cloud", help="a recorded cloud, segmented here first")
    c.add_argument("--topic", help="with --cloud: the bag's PointCloud2 topic")
    c.add_argument("--up", help="with --cloud: the up direction, as slipnav segment --up takes it")
    c.add_argument("--config", help="with --cloud: perception YAML")
    c.add_argument("--octomap", help="the occupied space (OctoMap .bt) for body collision")
    c.add_argument("--no-collision", action="store_true", help="no body collision")
    c.add_argument("--robot", help="robot description (YAML)")
    c.add_argument("--resolution", type=float, default=0.05, help="cell size [m] (default 0.05)")
    c.add_argument("--headings", type=int, default=16, help="heading bins over 360 deg (default 16)")
    c.add_argument("--threshold", type=float, default=0.2, help="Isg below this is lethal (default 0.2)")
    c.add_argument("--tile", type=float, default=10.0, help="tile side [m] (default 10)")
    c.add_argument("-o", "--output", default="slipnav_costmap", help="output folder")
    cluster_options(c)
    c.set_defaults(run=costmap_command)

    b = sub.add_parser("benchmark", help="scenes x planners x seeds as tasks, into one OMPL benchmark database")
    b.add_argument("--scenes", nargs="+", default=["two_ramps", "tab4_A_mu1", "ramp_12deg"],
                   help="embedded scenes (default all three)")
    b.add_argument("--map", help="a terrain map JSON as the one scene (with --start and --goal)")
    b.add_argument("--start", help="with --map: x,y,yaw_deg")
    b.add_argument("--goal", help="with --map: x,y,yaw_deg")
    b.add_argument("--planners", nargs="+", default=["RRTConnect", "RRTstar", "PRMstar", "LazyPRMstar"])
    b.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    b.add_argument("--runs", type=int, default=1, help="runs per task (default 1)")
    b.add_argument("--time", type=float, default=1.0, help="time per run [s] (default 1)")
    b.add_argument("--logs", help="folder for the OMPL logs (default: next to the database)")
    b.add_argument("-o", "--output", default="slipnav_campaign.db", help="the database (SQLite)")
    cluster_options(b)
    b.set_defaults(run=benchmark_command)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        args.run(args)
    except (ValueError, RuntimeError, OSError) as e:
        print(f"slipnav.distributed {args.command}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
