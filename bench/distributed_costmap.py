"""Tiled costmaps on Dask against one process, on a generated 200 m x 200 m field.

The field is the benchmark field's terrain (slipnav.scenes.terrain_field: level ground, ramps,
ridges, valleys and steps, 12 m wide) laid side by side until it is 200 m x 204 m. The costmap
(0.25 m cells, 8 headings: 5.2 M states) is computed in one process (Evaluator.costmap), then by
slipnav.distributed.tiled_costmap on a LocalCluster of 1 and of 2 worker processes of one thread
each; every result is checked equal, cell for cell, to the one-process costmap. The three run in
turn for --repeats rounds, in the reverse order every other round; each Dask run is a fresh
cluster, a warm-up job, then --jobs timed jobs whose median counts; the speed-up is
the median of the rounds' ratios; the per-tile overhead is (1-worker time - one-process time) /
tiles.

    PYTHONPATH=build/release/python python3 bench/distributed_costmap.py
"""

import argparse
import os
import statistics
import sys
import time

import numpy as np

import slipnav
import slipnav.distributed as sd


def shifted(surface, dy):
    s = slipnav.Surface()
    s.normal = surface.normal
    s.offset_m = surface.offset_m - surface.normal[1] * dy  # n·(p − (0, dy, 0)) + d = 0
    b = surface.boundary
    b[:, 1] += dy
    s.boundary = b
    s.area_m2, s.mu_s, s.traversable = surface.area_m2, surface.mu_s, surface.traversable
    s.inlier_count, s.fit_rms_m = surface.inlier_count, surface.fit_rms_m
    return s


def field(size_m):
    """Strips of the benchmark field, 12 m apart in y, until the field is at least size_m square."""
    strip = slipnav.scenes.terrain_field(size_m)
    width = strip.max_xy[1] - strip.min_xy[1]
    surfaces, edges, pairs = [], [], []
    for k in range(int(np.ceil(size_m / width))):
        base = len(surfaces)
        surfaces += [shifted(s, k * width) for s in strip.surfaces]
        for e in strip.edges:
            f = slipnav.Edge()
            f.a, f.b = e.a + [0, k * width, 0], e.b + [0, k * width, 0]
            f.surface1, f.surface2 = e.surface1 + base, e.surface2 + base
            f.dihedral_rad, f.shape, f.step_height_m = e.dihedral_rad, e.shape, e.step_height_m
            edges.append(f)
        for p in strip.pairs:
            q = slipnav.SurfacePair()
            q.surface1, q.surface2 = p.surface1 + base, p.surface2 + base
            q.edge = p.edge + k * len(strip.edges) if p.edge >= 0 else -1
            pairs.append(q)
    # the 2.5D index holds at most 10 M cells: 0.1 m over 200 m
    return slipnav.TerrainMap(surfaces, edges, pairs, index_resolution_m=0.1)


def timed_once(fn):
    t = time.perf_counter()
    result = fn()
    return time.perf_counter() - t, result


def timed_with_cpu(fn):
    """(wall seconds, this process's CPU seconds over all its threads, result)."""
    c, t = time.process_time(), time.perf_counter()
    result = fn()
    return time.perf_counter() - t, time.process_time() - c, result


def dask_run(workers, terrain, args):
    """A fresh LocalCluster of `workers` processes: one warm-up job (imports, first allocations),
    then --jobs timed ones, as a long-lived cluster runs them. Returns (median seconds, median CPU
    seconds of this process: the client and the LocalCluster's scheduler, the last costmap)."""
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        def job():
            return sd.tiled_costmap(client, terrain, resolution_m=args.resolution, headings=args.headings,
                                    tile_m=args.tile, progress=False)
        job()
        runs = [timed_with_cpu(job) for _ in range(args.jobs)]
        return statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs), runs[-1][2]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=float, default=200.0, help="field side [m]")
    ap.add_argument("--resolution", type=float, default=0.25)
    ap.add_argument("--headings", type=int, default=8)
    ap.add_argument("--tile", type=float, default=34.0, help="tile side [m]")
    ap.add_argument("--repeats", type=int, default=5, help="rounds of (one process, 1 worker, 2 workers)")
    ap.add_argument("--jobs", type=int, default=3, help="timed jobs on each cluster (their median counts)")
    args = ap.parse_args()

    sd.configure_dask()

    terrain = field(args.size)
    ev = slipnav.Evaluator(terrain)
    grid = slipnav.costmap_grid(terrain, args.resolution)
    tiles = len(sd.tile_windows(grid.width, grid.height, max(1, int(round(args.tile / args.resolution)))))
    states = grid.width * grid.height * args.headings
    print(f"field {terrain.max_xy[0] - terrain.min_xy[0]:.0f} m x {terrain.max_xy[1] - terrain.min_xy[1]:.0f} m, "
          f"{len(terrain.surfaces)} surfaces; {grid.width} x {grid.height} cells x {args.headings} headings "
          f"= {states / 1e6:.2f} M states; {tiles} tiles of {args.tile:g} m; {os.cpu_count()} cores")
    # The three configurations run in turn, round after round, so that each round's ratios compare
    # runs a few seconds apart: a shared machine's speed drifts more from minute to minute than
    # between neighbouring runs.
    one, w1, w2, cpu2 = [], [], [], []
    _, whole = timed_once(lambda: ev.costmap(args.resolution, args.headings, threads=1))  # warm-up
    for r in range(args.repeats):
        # Even rounds run (one process, 1 worker, 2 workers), odd rounds the reverse: a drift of the
        # machine's speed across a round then favours neither side of the ratio over two rounds.
        if r % 2 == 0:
            t1, _ = timed_once(lambda: ev.costmap(args.resolution, args.headings, threads=1))
            tw1, _, cm1 = dask_run(1, terrain, args)
            tw2, c2, cm2 = dask_run(2, terrain, args)
        else:
            tw2, c2, cm2 = dask_run(2, terrain, args)
            tw1, _, cm1 = dask_run(1, terrain, args)
            t1, _ = timed_once(lambda: ev.costmap(args.resolution, args.headings, threads=1))
        for cm in (cm1, cm2):
            if not (np.array_equal(cm.isg, whole.isg, equal_nan=True) and cm.verdicts == whole.verdicts):
                sys.exit("tiled costmap differs from the one-process costmap")
        one.append(t1), w1.append(tw1), w2.append(tw2), cpu2.append(c2)
        print(f"round {r + 1}: one process {t1:5.2f} s, 1 worker {tw1:5.2f} s, 2 workers {tw2:5.2f} s: "
              f"2 workers / 1 worker {tw1 / tw2:.2f}x; client and scheduler CPU with 2 workers {c2:.2f} s; "
              f"every costmap identical to the one-process one", flush=True)
    med = statistics.median
    ratios = [a / b for a, b in zip(w1, w2)]
    print(f"one process          : {med(one):7.2f} s  ({states / med(one) / 1e3:.0f} k states/s)")
    print(f"Dask, 1 worker       : {med(w1):7.2f} s")
    print(f"Dask, 2 workers      : {med(w2):7.2f} s")
    print(f"2 workers / 1 worker : median {med(ratios):.2f}x of the rounds' ratios "
          f"(min {min(ratios):.2f}x, max {max(ratios):.2f}x)")
    print(f"client + scheduler   : {med(cpu2):7.2f} s of CPU while 2 workers run ({med(cpu2) / (2 * med(w2)):.0%} "
          f"of the two cores)")
    print(f"per-tile overhead    : {med([b - a for a, b in zip(one, w1)]) / tiles * 1e3:.0f} ms "
          f"(1-worker time - one-process time, median of the rounds, over {tiles} tiles)")


if __name__ == "__main__":
    main()
