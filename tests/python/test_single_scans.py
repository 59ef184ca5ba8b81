"""Single scans of real spinning LiDARs, simulated over generated scenes: the sensor models against
their geometry, and the ground found as one surface per plane, not one per ring."""

import math

import numpy as np
import pytest

import slipnav


def test_real_lidar_rings_on_level_ground():
    # A VLP-16 about a metre above the step's upper level: its downward beams (−15° … −1°, 2°
    # apart) meet that level on circles of radius h / tan(−e) around the sensor.
    truth = slipnav.scenes.generated("step")["truth"]
    sensor = np.array([-1.8, 0.8, 1.0])
    pts, label = slipnav.scenes.sample_lidar("step", 1, "vlp16", [(sensor, 0.0)])
    upper = pts[label == 1].astype(float)
    assert len(upper) > 500
    h = sensor[2] - truth.height_at(1.5, 0.0)
    radii = np.array([h / math.tan(math.radians(-e)) for e in np.linspace(-15, 15, 16) if e < 0])
    r = np.hypot(upper[:, 0] - sensor[0], upper[:, 1] - sensor[1])
    nearest = np.abs(r[:, None] - radii[None, :]).min(axis=1)
    assert nearest.max() < 0.1  # 2 cm of range noise along the beam
    seen = {int(np.argmin(np.abs(radii - x))) for x in r}
    assert seen == {0, 1, 2}  # 3.3, 3.9 and 4.6 m out: the rings that fall on the 3 m deep level
    with pytest.raises(ValueError, match="unknown LiDAR model 'vlp32'"):
        slipnav.scenes.sample_lidar("step", 1, "vlp32", [(sensor, 0.0)])


def level_surfaces(seg, truth_surface):
    """Segmented surfaces within 1° of a truth surface's normal and with their centroid on it."""
    out = []
    for s in seg.map.surfaces:
        c = s.boundary.mean(axis=0)
        if math.degrees(math.acos(min(1.0, abs(float(np.dot(s.normal, truth_surface.normal)))))) <= 1.0 and \
                abs(float(np.dot(truth_surface.normal, c)) + truth_surface.offset_m) < 0.03:
            out.append(s)
    return out


def covered(seg, truth, sensor_xy):
    """Share of the true traversable ground within 20 m covered by a surface within 1° of the truth."""
    lo, hi = truth.min_xy, truth.max_xy
    xs, ys = np.meshgrid(np.arange(lo[0], hi[0], 0.1) + 0.05, np.arange(lo[1], hi[1], 0.1) + 0.05)
    xy = np.c_[xs.ravel(), ys.ravel()]
    xy = xy[np.hypot(xy[:, 0] - sensor_xy[0], xy[:, 1] - sensor_xy[1]) <= 20.0]
    t = truth.surfaces_at(xy)
    keep = np.array([i >= 0 and truth.surfaces[i].traversable for i in t])
    xy, t = xy[keep], t[keep]
    m = seg.map.surfaces_at(xy)
    ok = [j >= 0 and math.degrees(math.acos(min(1.0, abs(float(np.dot(seg.map.surfaces[j].normal,
                                                                        truth.surfaces[i].normal)))))) <= 1.0
          for i, j in zip(t, m)]
    return float(np.mean(ok))


def test_a_32_beam_scan_of_a_step_gives_a_surface_per_level():
    truth = slipnav.scenes.generated("step")["truth"]
    sensor = np.array([-1.8, 0.8, 1.0])
    pts, _ = slipnav.scenes.sample_lidar("step", 1, "hdl32", [(sensor, 0.0)])
    rings = slipnav.segment(pts, up="none", config_yaml="scan_gaps: {per_range: 0}")
    bridged = slipnav.segment(pts, up="none")
    lower, upper = truth.surfaces[0], truth.surfaces[1]
    # Ring by ring: the two levels break into many thin surfaces.
    assert len(level_surfaces(rings, lower)) + len(level_surfaces(rings, upper)) >= 3
    assert len(rings.map.surfaces) >= 10
    # Across the ring gaps: each level is one large surface (and a piece the riser's shadow cuts off).
    assert len(level_surfaces(bridged, upper)) <= 2 and len(level_surfaces(bridged, lower)) <= 2
    assert len(bridged.map.surfaces) <= 6
    assert max(s.area_m2 for s in level_surfaces(bridged, upper)) > 0.6 * upper.area_m2
    # ... and covers more than twice as much of the true ground
    assert covered(bridged, truth, sensor[:2]) > 2.0 * covered(rings, truth, sensor[:2])
