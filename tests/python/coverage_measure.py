"""Ground coverage measures of single scans, computed from the returns and the ground truth alone."""

import math

import numpy as np


def flat_cells(points_world, res, max_tilt_deg, max_rms_m, min_points=8, keep=None):
    """Centres of the res-cells whose returns, with their eight neighbours' (at least min_points),
    fit a plane within max_tilt_deg of level with an RMS under max_rms_m; `keep(cx, cy)`, where
    given, picks the cells looked at."""
    p = np.asarray(points_world, dtype=float)
    ij = np.floor(p[:, :2] / res).astype(np.int64)
    order = np.lexsort((ij[:, 1], ij[:, 0]))
    p, ij = p[order], ij[order]
    keys, start, count = np.unique(ij, axis=0, return_index=True, return_counts=True)
    cells = {(int(k[0]), int(k[1])): p[s:s + c] for k, s, c in zip(keys, start, count)}
    out = []
    for (i, j) in cells:
        cx, cy = (i + 0.5) * res, (j + 0.5) * res
        if keep is not None and not keep(cx, cy):
            continue
        q = np.concatenate([cells[(i + a, j + b)] for a in (-1, 0, 1) for b in (-1, 0, 1) if (i + a, j + b) in cells])
        if len(q) < min_points:
            continue
        w, v = np.linalg.eigh(np.cov((q - q.mean(0)).T, bias=True))
        n = v[:, 0] * np.sign(v[2, 0] or 1.0)
        if math.degrees(math.acos(min(1.0, n[2]))) < max_tilt_deg and math.sqrt(max(w[0], 0.0)) < max_rms_m:
            out.append((cx, cy))
    return np.array(out).reshape(-1, 2)


def level_ground_cells(points_world, sensor_xy, res=0.2, radius=20.0):
    """Centres of the res-cells within `radius` of the sensor whose returns, with their eight
    neighbours' (at least 5), fit a plane within 5° of level with an RMS under 3 cm."""
    p = np.asarray(points_world, dtype=float)
    p = p[np.hypot(p[:, 0] - sensor_xy[0], p[:, 1] - sensor_xy[1]) < radius + 2 * res]
    return flat_cells(p, res, 5.0, 0.03, min_points=5,
                      keep=lambda cx, cy: math.hypot(cx - sensor_xy[0], cy - sensor_xy[1]) <= radius)


def true_ground(truth, sensor_xy, step=0.1, radius=20.0):
    """Centres of the step-cells over the truth's traversable ground within `radius` of the sensor,
    and the truth surface under each."""
    lo, hi = truth.min_xy, truth.max_xy
    xs, ys = np.meshgrid(np.arange(lo[0], hi[0], step) + 0.5 * step, np.arange(lo[1], hi[1], step) + 0.5 * step)
    xy = np.c_[xs.ravel(), ys.ravel()]
    xy = xy[np.hypot(xy[:, 0] - sensor_xy[0], xy[:, 1] - sensor_xy[1]) <= radius]
    t = truth.surfaces_at(xy)
    keep = np.array([i >= 0 and truth.surfaces[i].traversable for i in t], dtype=bool)
    return xy[keep], t[keep]


def covered_within(terrain, truth, xy, truth_ids, max_deg=1.0):
    """Per point: a surface of `terrain` lies over it with its normal within max_deg of the truth
    surface's there."""
    m = terrain.surfaces_at(xy)
    return np.array([j >= 0 and math.degrees(math.acos(min(1.0, abs(float(np.dot(terrain.surfaces[j].normal,
                                                                            truth.surfaces[i].normal)))))) <= max_deg
                     for i, j in zip(truth_ids, m)], dtype=bool)


def traversable_somewhere(evaluator, cells_xy, headings=8):
    """Per cell: some heading of `headings` is a valid pose."""
    n = len(cells_xy)
    yaw = np.repeat(np.arange(headings) * 2 * np.pi / headings, n)
    r = evaluator.evaluate_many(np.tile(cells_xy[:, 0], headings), np.tile(cells_xy[:, 1], headings), yaw)
    return (r["rejection"] == 0).reshape(headings, n).any(axis=0)


# Elevation spreads of the real spinning LiDARs, from their data sheets [deg].
SENSOR_ELEVATION_DEG = {"vlp16": (-15.0, 15.0), "hdl32": (-30.67, 10.67), "os1-64": (-22.5, 22.5),
                        "os1-128": (-22.5, 22.5)}


def truth_heights(truth, xy):
    """The height of the truth's surface over each xy (NaN where it has none), from its planes."""
    s = truth.surfaces_at(xy)
    n = np.array([t.normal for t in truth.surfaces])
    d = np.array([t.offset_m for t in truth.surfaces])
    z = np.full(len(xy), np.nan)
    k = s >= 0
    nk = n[s[k]]
    z[k] = -(nk[:, 0] * xy[k, 0] + nk[:, 1] * xy[k, 1] + d[s[k]]) / nk[:, 2]
    return z


def visible_from(truth, sensor_position, xy, elevation_deg, step_m=0.02):
    """Per xy (on the truth's ground): the sensor sees it — the point lies within its elevation
    spread, its surface faces the sensor (a slope falling away behind a crest more steeply than
    the line of sight is seen from behind, through the ground, by no beam), and nothing of the
    truth rises above the line of sight between them (sampled every step_m, up to 5 cm short of
    the point)."""
    s = np.asarray(sensor_position, dtype=float)
    z = truth_heights(truth, xy)
    d = np.c_[xy - s[:2], z - s[2]]
    horizontal = np.hypot(d[:, 0], d[:, 1])
    elevation = np.degrees(np.arctan2(d[:, 2], horizontal))
    ids = truth.surfaces_at(xy)
    normals = np.array([t.normal for t in truth.surfaces])[np.maximum(ids, 0)]
    facing = (ids >= 0) & (np.einsum("ij,ij->i", normals, -d) > 0.0)
    seen = (elevation >= elevation_deg[0]) & (elevation <= elevation_deg[1]) & np.isfinite(z) & facing
    for i in np.where(seen)[0]:
        length = np.linalg.norm(d[i])
        t = np.arange(step_m, max(step_m, length - 0.05), step_m) / length
        if len(t) == 0:
            continue
        q = s + t[:, None] * d[i]
        h = truth_heights(truth, q[:, :2])
        if np.any(h > q[:, 2] + 0.01):
            seen[i] = False
    return seen
