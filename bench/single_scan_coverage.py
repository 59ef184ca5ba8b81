"""How much ground single scans put in the terrain map: the figures of docs/perception.md,
"Single scans".

Real scans (../shared/realdata, when present): the level-ground cells within 20 m of the sensor
(tests/python/coverage_measure.py, from the returns alone), the share in the map and the share
where the robot stands validly in one of 8 headings, with the ring gaps bridged (the default) and
with the rings alone (`scan_gaps: {per_range: 0}`); the OS1-128 scan also thinned by its ring
field to 64, 32 and 16 beams (two choices of beams each).

Generated scenes: one scan of each from its first sensor position, 1 m above the ground, by each
real LiDAR model (segmented with the sensor's position given); the share of the true traversable
ground within 20 m covered by a surface within 1° of the truth, over all of it, beyond the
innermost ground return (the blind circle), and over the ground the sensor sees (within its
elevation spread, with nothing of the truth across the line of sight:
tests/python/coverage_measure.py); and the worst normal error of a ground surface against the
truth surface most of its points hit.

    PYTHONPATH=build/release/python python3 bench/single_scan_coverage.py [--realdata DIR]
"""

import argparse
import math
import os
import sys

import numpy as np

import slipnav

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))
from coverage_measure import (SENSOR_ELEVATION_DEG, covered_within, level_ground_cells,  # noqa: E402
                              traversable_somewhere, true_ground, visible_from)

REAL_SCANS = ["hdl32_outdoor_scan/251370668.pcd", "ouster128_campus_road/000002.pcd"]
RINGS_ALONE = "scan_gaps: {per_range: 0}"


def real_scan(path, config_yaml, every=1, offset=0):
    """Coverage of a real scan; every > 1 keeps the beams whose ring is offset mod every (the
    OS1-128 thinned to 64, 32 or 16 beams spread over its own elevation range)."""
    points, report = slipnav.read_cloud(path, return_report=True)
    if every > 1:
        points = points[report["ring"] % every == offset]
    seg = slipnav.segment(points, up="auto", config_yaml=config_yaml)
    cells = level_ground_cells(seg.points_world, (0.0, 0.0))  # the sensor at the cloud's origin
    ev = slipnav.Evaluator(seg.map, occupancy=seg.occupancy, occupancy_resolution_m=seg.occupancy_resolution_m)
    return len(cells), (seg.map.surfaces_at(cells) >= 0).mean(), traversable_somewhere(ev, cells).mean()


def angle_deg(a, b):
    return math.degrees(math.acos(min(1.0, abs(float(np.dot(a, b))))))


def generated_scan(name, sensor, height=1.0):
    truth = slipnav.scenes.generated(name)["truth"]
    p0, yaw = slipnav.scenes.generated(name)["sensors"][0]
    pose = np.array([p0[0], p0[1], (truth.height_at(p0[0], p0[1]) or 0.0) + height])
    pts, label = slipnav.scenes.sample_lidar(name, 1, sensor, [(pose, yaw)])
    seg = slipnav.segment(pts, up="none", sensor=pose)
    xy, t = true_ground(truth, pose[:2])
    r = np.hypot(xy[:, 0] - pose[0], xy[:, 1] - pose[1])
    ok = covered_within(seg.map, truth, xy, t)
    ground = np.array([i >= 0 and truth.surfaces[i].traversable for i in label])
    blind = np.hypot(pts[ground, 0] - pose[0], pts[ground, 1] - pose[1]).min() if ground.any() else 0.0
    worst = 0.0
    for k, s in enumerate(seg.map.surfaces):
        hits = label[(seg.point_surface == k) & (label >= 0)]
        if len(hits) < 50 or not s.traversable:
            continue
        tk = np.bincount(hits).argmax()
        if truth.surfaces[tk].traversable:
            worst = max(worst, angle_deg(s.normal, truth.surfaces[tk].normal))
    seen = r >= blind
    visible = visible_from(truth, pose, xy, SENSOR_ELEVATION_DEG[sensor])
    return (ok.mean(), ok[seen].mean() if seen.any() else 0.0, blind, ok[visible].mean() if visible.any() else 0.0,
            visible.mean(), worst)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--realdata", default=os.path.join(HERE, "..", "..", "shared", "realdata"))
    args = ap.parse_args()
    if os.path.isdir(args.realdata):
        print("real scan                            level cells  in map (rings alone -> bridged)  traversable")
        for scan in REAL_SCANS:
            path = os.path.join(args.realdata, scan)
            n, m0, t0 = real_scan(path, RINGS_ALONE)
            _, m1, t1 = real_scan(path, "")
            print(f"{scan:36s} {n:11d}  {100 * m0:5.1f} % -> {100 * m1:5.1f} %              "
                  f"{100 * t0:5.1f} % -> {100 * t1:5.1f} %")
        path = os.path.join(args.realdata, "ouster128_campus_road/000002.pcd")
        for every in (2, 4, 8):
            for offset in (0, every // 2):
                n, m0, t0 = real_scan(path, RINGS_ALONE, every, offset)
                _, m1, t1 = real_scan(path, "", every, offset)
                name = f"  ... rings {offset} mod {every} ({128 // every} beams)"
                print(f"{name:36s} {n:11d}  {100 * m0:5.1f} % -> {100 * m1:5.1f} %              "
                      f"{100 * t0:5.1f} % -> {100 * t1:5.1f} %")
    print("\ngenerated scene  sensor   covered  beyond the blind circle  of the ground seen (its share)"
          "  worst ground normal")
    for name, _ in slipnav.scenes.catalogue():
        for sensor in ("vlp16", "hdl32", "os1-128"):
            try:
                all_, seen, blind, visible, visible_share, worst = generated_scan(name, sensor)
            except slipnav.DataError as e:  # nothing segmentable in the scan
                print(f"{name:15s}  {sensor:7s}  {e}")
                continue
            print(f"{name:15s}  {sensor:7s}  {100 * all_:5.1f} %  {100 * seen:5.1f} % (beyond {blind:.1f} m)"
                  f"        {100 * visible:5.1f} % ({100 * visible_share:3.0f} %)           {worst:5.2f} deg")


if __name__ == "__main__":
    main()
