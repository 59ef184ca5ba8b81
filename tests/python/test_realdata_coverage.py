"""Single real scans (../shared/realdata): how much of the level ground the sensor saw is in the
terrain map and traversable, measured from the returns alone (coverage_measure.py)."""

import os

import numpy as np
import pytest

import slipnav
from coverage_measure import flat_cells, level_ground_cells, traversable_somewhere

REALDATA = os.environ.get("SLIPNAV_REALDATA", "")


def coverage(name, config_yaml="", every=1, offset=0, contact_set=False):
    """(level cells, share in the map, share traversable in some heading), the poses evaluated by
    the paper's model, or with contact_set by the contact-set margin (every split of the wheels)."""
    points, report = slipnav.read_cloud(os.path.join(REALDATA, name), return_report=True)
    if every > 1:  # the beams whose ring is offset mod every: a sparser sensor's scan
        points = points[report["ring"] % every == offset]
    seg = slipnav.segment(points, up="auto", config_yaml=config_yaml)
    sensor_xy = (seg.R_world_cloud @ np.zeros(3))[:2]  # the sensor at the cloud's origin
    cells = level_ground_cells(seg.points_world, sensor_xy)
    in_map = seg.map.surfaces_at(cells) >= 0
    ev = slipnav.Evaluator(seg.map, occupancy=seg.occupancy, occupancy_resolution_m=seg.occupancy_resolution_m,
                           contact_set=contact_set)
    return len(cells), in_map.mean(), traversable_somewhere(ev, cells).mean()


@pytest.mark.parametrize("name, min_in_map, min_traversable", [
    ("hdl32_outdoor_scan/251370668.pcd", 0.90, 0.70),      # 32 beams, 64 k points
    ("ouster128_campus_road/000002.pcd", 0.95, 0.90),      # 128 beams, 208 k points
])
def test_level_ground_of_a_single_scan_is_in_the_map(name, min_in_map, min_traversable):
    cells, in_map, traversable = coverage(name)
    assert cells > 300
    assert in_map >= min_in_map, (cells, in_map, traversable)
    assert traversable >= min_traversable, (cells, in_map, traversable)


def test_nine_tenths_of_the_128_beam_scans_level_ground_is_traversable_with_the_contact_set_margin():
    # The paper's model rejects the poses whose wheels stand on surfaces split diagonally or on
    # three surfaces (the borders between the sidewalk's and the road's small surfaces); the
    # contact-set margin evaluates them, and most hold.
    name = "ouster128_campus_road/000002.pcd"
    cells, _, paper = coverage(name)
    _, _, contact_set = coverage(name, contact_set=True)
    assert contact_set >= 0.90, (cells, paper, contact_set)
    assert contact_set > paper, (cells, paper, contact_set)


def test_without_bridging_the_rings_leave_gaps():
    cells, in_map, traversable = coverage("hdl32_outdoor_scan/251370668.pcd", "scan_gaps: {per_range: 0}")
    assert in_map < 0.80 and traversable < 0.55, (in_map, traversable)


@pytest.mark.parametrize("offset", [0, 2])
def test_a_32_beam_scan_keeps_its_ground_across_the_ring_gaps(offset):
    # The OS1-128 scan thinned by its ring field to every 4th beam (1.4° apart, as an HDL-32's):
    # ring by ring little of its level ground is traversable (each ring is a thin surface, and a
    # pose between two is a wheel over a gap); across the ring gaps, many times as much (at least
    # four), and over 85 % of it in the map.
    name = "ouster128_campus_road/000002.pcd"
    cells, in_map, traversable = coverage(name, every=4, offset=offset)
    _, rings_in_map, rings_traversable = coverage(name, "scan_gaps: {per_range: 0}", every=4, offset=offset)
    assert cells > 200
    assert in_map >= max(0.85, rings_in_map), (in_map, rings_in_map)
    assert traversable > max(0.35, 4.0 * rings_traversable), (traversable, rings_traversable)


@pytest.mark.parametrize("offset", [0, 4])
def test_a_16_beam_scan_has_four_fifths_of_its_level_ground_in_the_map(offset):
    # Every 8th beam of the OS1-128 (2.8° apart, a VLP-16's spacing over a wider spread): rings 3-6 m
    # apart beyond 10 m, most of them bridged.
    cells, in_map, traversable = coverage("ouster128_campus_road/000002.pcd", every=8, offset=offset)
    assert cells > 300
    assert in_map >= 0.80, (cells, in_map, traversable)
    assert traversable >= 0.20, (cells, in_map, traversable)


@pytest.mark.parametrize("name", ["hdl32_outdoor_scan/251370668.pcd", "ouster128_campus_road/000002.pcd",
                                  "drc_terrain_med/terrain_med.pcd"])
def test_the_ground_returns_lie_inside_their_surfaces(name):
    # Every return of a ground surface is ground the sensor saw: the map holds it. Where two
    # surfaces meet, their boundaries are snapped onto the edge line; a line placed inside one of
    # them (a plane fitted to a narrow strip, border samples a few voxels across) must not cut its
    # observed ground away. Of the returns on traversable surfaces, at most 1 % lie outside every
    # surface's boundary (the boundaries are traced on the voxels and simplified to 4 cm).
    seg = slipnav.segment(slipnav.read_cloud(os.path.join(REALDATA, name)), up="auto")
    traversable = np.array([s.traversable for s in seg.map.surfaces])
    ground = (seg.point_surface >= 0) & traversable[np.maximum(seg.point_surface, 0)]
    assert ground.sum() > 10000
    outside = seg.map.surfaces_at(seg.points_world[ground, :2]) < 0
    assert outside.mean() <= 0.01, (ground.sum(), outside.sum())


def test_the_block_tops_of_the_drc_field_are_in_the_map():
    # The DRC cinder-block field (tilted 6–20° tiles, a pitched sensor frame): the 5 cm cells whose
    # returns fit a plane within 25° of level to 1 cm RMS are block tops; nine in ten are in the map.
    seg = slipnav.segment(slipnav.read_cloud(os.path.join(REALDATA, "drc_terrain_med/terrain_med.pcd")), up="auto")
    tops = flat_cells(seg.points_world, 0.05, 25.0, 0.01)
    assert len(tops) > 2000
    assert (seg.map.surfaces_at(tops) >= 0).mean() >= 0.90


def bridged_ground_error(seg, full_points, cell=0.1, radius=20.0):
    """Over the 0.1 m cells within `radius` of the sensor under a traversable surface of `seg`'s map
    with no return of `seg` in the cell or its eight neighbours (ground the map bridges), where
    `full_points` (the same place seen densely, in the same frame) has returns: per cell, whether
    the surface there is a ramp (a surface with no return of its own) and the largest height
    difference between those returns and the surface."""
    def keys(xy):
        ij = np.floor(xy / cell).astype(np.int64)
        return ij[:, 0] * 1_000_003 + ij[:, 1]
    c = np.arange(-radius, radius, cell) + 0.5 * cell
    q = np.stack(np.meshgrid(c, c), axis=-1).reshape(-1, 2)
    q = q[np.hypot(q[:, 0], q[:, 1]) <= radius]
    surfaces = seg.map.surfaces
    sid = seg.map.surfaces_at(q)
    traversable = np.array([s.traversable for s in surfaces])
    q, sid = q[(sid >= 0) & traversable[np.maximum(sid, 0)]], sid[(sid >= 0) & traversable[np.maximum(sid, 0)]]
    seen = set(keys(seg.points_world[:, :2]))
    near = np.zeros(len(q), dtype=bool)
    for dx in (-cell, 0.0, cell):
        for dy in (-cell, 0.0, cell):
            near |= np.isin(keys(q + [dx, dy]), list(seen))
    q, sid = q[~near], sid[~near]
    normal = np.array([surfaces[k].normal for k in sid])
    offset = np.array([surfaces[k].offset_m for k in sid])
    height = -(normal[:, 0] * q[:, 0] + normal[:, 1] * q[:, 1] + offset) / normal[:, 2]
    index = {k: i for i, k in enumerate(keys(q))}
    worst = np.full(len(q), -1.0)
    for k, z in zip(keys(full_points[:, :2]), full_points[:, 2]):
        i = index.get(k)
        if i is not None:
            worst[i] = max(worst[i], abs(z - height[i]))
    has = worst >= 0.0
    ramp = np.array([surfaces[k].inlier_count == 0 for k in sid])
    return ramp[has], worst[has]


@pytest.mark.parametrize("every, offset", [(4, 0), (4, 2), (8, 0), (8, 4)])
def test_the_ground_a_thinned_scan_bridges_is_where_the_full_scan_saw_it(every, offset):
    # The OS1-128 scan thinned to 32 or 16 beams leaves most of its ground between rings unobserved;
    # the full scan saw it. Where the thinned map bridges a ring gap — one plane across it, or a ramp
    # through the ends of two rings on different planes that meet nowhere inside it — the full
    # scan's returns lie within 10 cm of the bridged surface in nine cells of ten or more (both in
    # the frame the full scan is levelled by). The ramps add traversable ground.
    name = os.path.join(REALDATA, "ouster128_campus_road/000002.pcd")
    points, report = slipnav.read_cloud(name, return_report=True)
    full = slipnav.segment(points, up="auto")
    up = ",".join(repr(float(x)) for x in full.up_in_cloud)
    thinned = points[report["ring"] % every == offset]
    seg = slipnav.segment(thinned, up=up)
    ramp, worst = bridged_ground_error(seg, full.points_world)
    assert ramp.sum() > 100 and (~ramp).sum() > 4000, (ramp.sum(), (~ramp).sum())
    assert (worst[ramp] <= 0.1).mean() >= 0.85, np.percentile(worst[ramp], [50, 90])
    assert (worst[~ramp] <= 0.1).mean() >= 0.90, np.percentile(worst[~ramp], [50, 90])

    cells = level_ground_cells(seg.points_world, (0.0, 0.0))
    no_ramps = slipnav.segment(thinned, up=up, config_yaml="scan_gaps: {ramp_max_deg: 0}")
    with_ramps = traversable_somewhere(slipnav.Evaluator(seg.map, occupancy=seg.occupancy,
                                                         occupancy_resolution_m=seg.occupancy_resolution_m), cells)
    without = traversable_somewhere(slipnav.Evaluator(no_ramps.map, occupancy=no_ramps.occupancy,
                                                      occupancy_resolution_m=no_ramps.occupancy_resolution_m), cells)
    assert with_ramps.mean() > without.mean() + 0.01, (with_ramps.mean(), without.mean())
