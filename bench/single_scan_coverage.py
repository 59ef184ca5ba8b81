"""How much ground single scans put in the terrain map: the figures of docs/perception.md,
"Single scans".

Real scans (../shared/realdata, when present): the level-ground cells within 20 m of the sensor
(tests/python/coverage_measure.py, from the returns alone), the share in the map and the share
where the robot stands validly in one of 8 headings, with the ring gaps bridged (the default) and
with the rings alone (`scan_gaps: {per_range: 0}`), the poses evaluated by the paper's model
and by the contact-set margin (`contact_set=True`: also the diagonal splits and the wheels on
three surfaces); the OS1-128 scan also thinned by its ring
field to 64, 32 and 16 beams (two choices of beams each); the 32- and 16-beam thinnings, levelled by
the full scan's up direction, also against the full scan's map: the share of their level cells the
full scan's map makes traversable.

Generated scenes: one scan of each from its first sensor position, 1 m above the ground, by each
real LiDAR model (segmented with the sensor's position given); the share of the true traversable
ground within 20 m covered by a surface within 1° of the truth, over all of it, beyond the
innermost ground return (the blind circle), and over the ground the sensor sees (within its
elevation spread, facing it, with nothing of the truth across the line of sight:
tests/python/coverage_measure.py); and the worst normal error of a ground surface against the
truth surface most of its points hit.

With --lost, what the level cells lost on the real scans are (the OS1-128 also thinned to 32
beams): those in the map where no heading is valid, and of them the ones with a wheel inside the
blind circle (nearer the sensor than any ground return in its azimuth) in every heading; the
wheels over a gap there (the first heading with one) with and without a return within 0.1 m; and
the level cells in the map on a surface tilted more than 5°; and the gaps under wheels on the
DRC block field's tops.

    PYTHONPATH=build/release/python python3 bench/single_scan_coverage.py [--realdata DIR] [--lost]
"""

import argparse
import math
import os
import sys

import numpy as np

import slipnav

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))
from coverage_measure import (SENSOR_ELEVATION_DEG, covered_within, flat_cells, level_ground_cells,  # noqa: E402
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
    cs = slipnav.Evaluator(seg.map, occupancy=seg.occupancy, occupancy_resolution_m=seg.occupancy_resolution_m,
                           contact_set=True)
    return (len(cells), (seg.map.surfaces_at(cells) >= 0).mean(), traversable_somewhere(ev, cells).mean(),
            traversable_somewhere(cs, cells).mean())


def thinned_against_full(path, every, offset):
    """A thinned scan levelled by the full scan's up direction: its level cells, the share
    traversable on its own map, and the share traversable on the full scan's map (the same place
    seen by all 128 beams: how much of that ground the denser sensor finds drivable)."""
    points, report = slipnav.read_cloud(path, return_report=True)
    full = slipnav.segment(points, up="auto")
    up = ",".join(repr(float(x)) for x in full.up_in_cloud)
    seg = slipnav.segment(points[report["ring"] % every == offset], up=up)
    cells = level_ground_cells(seg.points_world, (0.0, 0.0))
    own = traversable_somewhere(slipnav.Evaluator(seg.map, occupancy=seg.occupancy,
                                                  occupancy_resolution_m=seg.occupancy_resolution_m), cells)
    dense = traversable_somewhere(slipnav.Evaluator(full.map, occupancy=full.occupancy,
                                                    occupancy_resolution_m=full.occupancy_resolution_m), cells)
    return len(cells), own.mean(), dense.mean()


WHEELS_C = np.array([[0.209, 0.199], [0.209, -0.199], [-0.191, 0.199], [-0.191, -0.199]])  # Lazaro, FL..RR


def wheels_xy(cell_xy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return cell_xy + np.c_[c * WHEELS_C[:, 0] - s * WHEELS_C[:, 1], s * WHEELS_C[:, 0] + c * WHEELS_C[:, 1]]


def returns_within(points_xy, queries_xy, radius):
    """Per query: some return lies within `radius` in XY (a hash of radius-sized cells)."""
    cells = {}
    for i, k in enumerate(map(tuple, np.floor(points_xy / radius).astype(np.int64))):
        cells.setdefault(k, []).append(i)
    out = []
    for q in queries_xy:
        i, j = np.floor(q / radius).astype(np.int64)
        near = [m for a in (-1, 0, 1) for b in (-1, 0, 1) for m in cells.get((i + a, j + b), [])]
        out.append(bool(near) and np.hypot(*(points_xy[near] - q).T).min() <= radius)
    return np.array(out, dtype=bool)


def lost_cells(path, every=1, offset=0, headings=8):
    """The breakdown of --lost for one scan (the sensor at the cloud's origin)."""
    points, report = slipnav.read_cloud(path, return_report=True)
    if every > 1:
        points = points[report["ring"] % every == offset]
    seg = slipnav.segment(points, up="auto")
    cells = level_ground_cells(seg.points_world, (0.0, 0.0))
    ev = slipnav.Evaluator(seg.map, occupancy=seg.occupancy, occupancy_resolution_m=seg.occupancy_resolution_m)
    n = len(cells)
    yaws = np.arange(headings) * 2 * np.pi / headings
    rej = ev.evaluate_many(np.tile(cells[:, 0], headings), np.tile(cells[:, 1], headings),
                           np.repeat(yaws, n))["rejection"].reshape(headings, n)
    sid = seg.map.surfaces_at(cells)
    lost = np.where((sid >= 0) & ~(rej == 0).any(axis=0))[0]
    # The blind circle per 5° of azimuth: the nearest return on a traversable surface.
    p, ps = seg.points_world, seg.point_surface
    ground = (ps >= 0) & np.array([s.traversable for s in seg.map.surfaces])[np.maximum(ps, 0)]
    sector = lambda xy: ((np.arctan2(xy[:, 1], xy[:, 0]) + np.pi) / (2 * np.pi) * 72).astype(int) % 72
    blind = np.full(72, np.inf)
    np.minimum.at(blind, sector(p[ground, :2]), np.hypot(p[ground, 0], p[ground, 1]))
    in_blind = lambda xy: np.hypot(xy[:, 0], xy[:, 1]) < blind[sector(xy)]
    all_blind = [all(in_blind(wheels_xy(cells[k], y)).any() for y in yaws) for k in lost]
    gap_wheels = []
    for k in lost:
        h = np.where(rej[:, k] == 2)[0]  # wheel_over_gap
        if len(h):
            q = wheels_xy(cells[k], yaws[h[0]])
            gap_wheels.extend(q[seg.map.surfaces_at(q) < 0])
    seen = returns_within(p[:, :2], np.array(gap_wheels).reshape(-1, 2), 0.1)
    tilt = np.array([math.degrees(math.acos(min(1.0, seg.map.surfaces[s].normal[2]))) if s >= 0 else 0.0 for s in sid])
    tilted = (sid >= 0) & (tilt > 5.0)
    return dict(cells=n, in_map=int((sid >= 0).sum()), lost=len(lost), blind=int(np.sum(all_blind)),
                gap_wheels=len(gap_wheels), gap_unseen=int((~seen).sum()), tilted=int(tilted.sum()),
                tilted_lost=int(np.isin(np.where(tilted)[0], lost).sum()))


def drc_gaps(path, headings=8, sample=800):
    """The DRC block field: its block tops (5 cm cells fitting a plane within 25° of level to 1 cm
    RMS), the share in the map, the share of the states on them with a wheel over a gap, and for a
    sample of those wheels the narrowest of four directions: the span between the ground on both
    sides (median) and the share with no surface within 0.6 m on one side."""
    seg = slipnav.segment(slipnav.read_cloud(path), up="auto")
    tops = flat_cells(seg.points_world, 0.05, 25.0, 0.01)
    ev = slipnav.Evaluator(seg.map, occupancy=seg.occupancy, occupancy_resolution_m=seg.occupancy_resolution_m)
    n = len(tops)
    yaws = np.arange(headings) * 2 * np.pi / headings
    rej = ev.evaluate_many(np.tile(tops[:, 0], headings), np.tile(tops[:, 1], headings),
                           np.repeat(yaws, n))["rejection"].reshape(headings, n)
    over_gap = np.argwhere(rej == 2)
    steps = np.arange(0.01, 3.0, 0.01)
    spans, open_side = [], []
    for h, k in over_gap[np.random.default_rng(0).choice(len(over_gap), min(sample, len(over_gap)), replace=False)]:
        q = wheels_xy(tops[k], yaws[h])
        w = q[seg.map.surfaces_at(q) < 0][0]
        best = None
        for a in np.arange(4) * np.pi / 4:
            d = np.array([math.cos(a), math.sin(a)])
            reach = []
            for sign in (1, -1):
                hit = np.where(seg.map.surfaces_at(w + sign * steps[:, None] * d) >= 0)[0]
                reach.append(steps[hit[0]] if len(hit) else np.inf)
            if best is None or sum(reach) < sum(best):
                best = reach
        spans.append(sum(best))
        open_side.append(max(best) > 0.6)
    return n, (seg.map.surfaces_at(tops) >= 0).mean(), (rej == 2).mean(), np.median(spans), np.mean(open_side)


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
    ap.add_argument("--lost", action="store_true", help="only what the real scans' lost level cells are")
    args = ap.parse_args()
    if args.lost:
        print("real scan                            level cells  in map  not traversable  (wheel in the blind circle)"
              "  gap wheels (no return within 0.1 m)  on a surface tilted > 5 deg (not traversable)")
        os1 = "ouster128_campus_road/000002.pcd"
        for scan, every, offset in [(REAL_SCANS[0], 1, 0), (os1, 1, 0), (os1, 4, 0)]:
            r = lost_cells(os.path.join(args.realdata, scan), every, offset)
            name = scan if every == 1 else f"  ... rings {offset} mod {every} ({128 // every} beams)"
            print(f"{name:36s} {r['cells']:11d}  {r['in_map']:6d}  {r['lost']:15d}  ({r['blind']:d})"
                  f"{'':27s}{r['gap_wheels']:5d} ({r['gap_unseen']:d}){'':25s}{r['tilted']:5d} ({r['tilted_lost']:d})")
        tops, in_map, gap_share, span, open_share = drc_gaps(os.path.join(args.realdata, "drc_terrain_med/terrain_med.pcd"))
        print(f"\ndrc_terrain_med: {tops} block-top cells, {100 * in_map:.0f} % in the map; a wheel over a gap in "
              f"{100 * gap_share:.0f} % of the states on them; across such a wheel the ground {span:.2f} m apart "
              f"(median), no surface within 0.6 m on one side for {100 * open_share:.0f} %")
        return
    if os.path.isdir(args.realdata):
        print("real scan                            level cells  in map (rings alone -> bridged)  traversable"
              "                 ... by the contact-set margin")
        for scan in REAL_SCANS:
            path = os.path.join(args.realdata, scan)
            n, m0, t0, c0 = real_scan(path, RINGS_ALONE)
            _, m1, t1, c1 = real_scan(path, "")
            print(f"{scan:36s} {n:11d}  {100 * m0:5.1f} % -> {100 * m1:5.1f} %              "
                  f"{100 * t0:5.1f} % -> {100 * t1:5.1f} %      {100 * c0:5.1f} % -> {100 * c1:5.1f} %")
        path = os.path.join(args.realdata, "ouster128_campus_road/000002.pcd")
        for every in (2, 4, 8):
            for offset in (0, every // 2):
                n, m0, t0, c0 = real_scan(path, RINGS_ALONE, every, offset)
                _, m1, t1, c1 = real_scan(path, "", every, offset)
                name = f"  ... rings {offset} mod {every} ({128 // every} beams)"
                print(f"{name:36s} {n:11d}  {100 * m0:5.1f} % -> {100 * m1:5.1f} %              "
                      f"{100 * t0:5.1f} % -> {100 * t1:5.1f} %      {100 * c0:5.1f} % -> {100 * c1:5.1f} %")
        print("\nthe thinned scans levelled as the full scan  level cells  traversable  ... on the full scan's map")
        for every in (4, 8):
            for offset in (0, every // 2):
                n, own, dense = thinned_against_full(path, every, offset)
                name = f"  rings {offset} mod {every} ({128 // every} beams)"
                print(f"{name:44s} {n:11d}  {100 * own:9.1f} %  {100 * dense:9.1f} %")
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
