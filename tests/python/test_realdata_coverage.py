"""Single real scans (../shared/realdata): how much of the level ground the sensor saw is in the
terrain map and traversable, measured from the returns alone (coverage_measure.py)."""

import os

import numpy as np
import pytest

import slipnav
from coverage_measure import level_ground_cells, traversable_somewhere

REALDATA = os.environ.get("SLIPNAV_REALDATA", "")


def coverage(name, config_yaml=""):
    points = slipnav.read_cloud(os.path.join(REALDATA, name))
    seg = slipnav.segment(points, up="auto", config_yaml=config_yaml)
    sensor_xy = (seg.R_world_cloud @ np.zeros(3))[:2]  # the sensor at the cloud's origin
    cells = level_ground_cells(seg.points_world, sensor_xy)
    in_map = seg.map.surfaces_at(cells) >= 0
    ev = slipnav.Evaluator(seg.map, occupancy=seg.occupancy, occupancy_resolution_m=seg.occupancy_resolution_m)
    return len(cells), in_map.mean(), traversable_somewhere(ev, cells).mean()


@pytest.mark.parametrize("name, min_in_map, min_traversable", [
    ("hdl32_outdoor_scan/251370668.pcd", 0.90, 0.70),      # 32 beams, 64 k points
    ("ouster128_campus_road/000002.pcd", 0.90, 0.80),      # 128 beams, 208 k points
])
def test_level_ground_of_a_single_scan_is_in_the_map(name, min_in_map, min_traversable):
    cells, in_map, traversable = coverage(name)
    assert cells > 300
    assert in_map >= min_in_map, (cells, in_map, traversable)
    assert traversable >= min_traversable, (cells, in_map, traversable)


def test_without_bridging_the_rings_leave_gaps():
    cells, in_map, traversable = coverage("hdl32_outdoor_scan/251370668.pcd", "scan_gaps: {per_range: 0}")
    assert in_map < 0.80 and traversable < 0.55, (in_map, traversable)
