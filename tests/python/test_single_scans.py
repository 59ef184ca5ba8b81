"""Single scans of real spinning LiDARs, simulated over generated scenes: the sensor models against
their geometry, and the ground found as one surface per plane, not one per ring."""

import json
import math

import numpy as np
import pytest

import slipnav
from conftest import run
from coverage_measure import SENSOR_ELEVATION_DEG, covered_within, true_ground, visible_from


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
    xy, t = true_ground(truth, sensor_xy)
    return float(np.mean(covered_within(seg.map, truth, xy, t)))


def test_a_32_beam_scan_of_a_step_gives_a_surface_per_level():
    truth = slipnav.scenes.generated("step")["truth"]
    sensor = np.array([-1.8, 0.8, 1.0])
    pts, _ = slipnav.scenes.sample_lidar("step", 1, "hdl32", [(sensor, 0.0)])
    rings = slipnav.segment(pts, up="none", config_yaml="scan_gaps: {per_range: 0}", sensor=sensor)
    bridged = slipnav.segment(pts, up="none", sensor=sensor)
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


def test_ground_across_a_ring_gap_where_the_slope_changes_is_each_planes():
    # An HDL-32 over the valley (two slopes meeting along its floor): rings on either slope are
    # different planes, and a ring gap across the line where they meet is ground, each plane's up
    # to that line. Against the truth: with the gaps across the slope change filled, more of the
    # true ground is covered by a surface within 1° of the true surface there, and what was
    # covered without them still is.
    truth, pose, pts, _ = scan_from_first_sensor("valley", "hdl32")
    split = slipnav.segment(pts, up="none", sensor=pose)
    apart = slipnav.segment(pts, up="none", sensor=pose, config_yaml="scan_gaps: {crease_max_deg: 0}")
    xy, t = true_ground(truth, pose[:2])
    with_split, without = covered_within(split.map, truth, xy, t), covered_within(apart.map, truth, xy, t)
    assert with_split.mean() > without.mean() + 0.01, (with_split.mean(), without.mean())
    assert with_split[without].mean() > 0.99
    # Where the planes meet inside a gap is a point of the edge between them: each of the valley's
    # three true edges (two convex, 10°; the concave floor, 20°) is found on its line, of its shape
    # and dihedral. (Without those points the edge at x = 1.5 m was taken for a concave one.)
    for t_edge in truth.edges:
        u = (t_edge.b - t_edge.a)[:2] / np.linalg.norm((t_edge.b - t_edge.a)[:2])
        def off_line(q):
            d = q[:2] - t_edge.a[:2]
            return abs(u[0] * d[1] - u[1] * d[0])
        found = [e for e in split.map.edges if max(off_line(e.a), off_line(e.b)) < 0.03]
        assert len(found) == 1, [(e.a, e.b) for e in split.map.edges]
        assert str(found[0].shape) == str(t_edge.shape)
        assert abs(found[0].dihedral_rad - t_edge.dihedral_rad) < np.radians(0.5)


def scan_from_first_sensor(name, sensor_model, height=1.0):
    """A scene's scan by a real LiDAR model from its first sensor position, `height` above the ground."""
    scene = slipnav.scenes.generated(name)
    truth = scene["truth"]
    (x, y, _), yaw = scene["sensors"][0]
    pose = np.array([x, y, (truth.height_at(x, y) or 0.0) + height])
    pts, label = slipnav.scenes.sample_lidar(name, 1, sensor_model, [(pose, yaw)])
    return truth, pose, pts, label


def seen_and_covered(seg, truth, pose, sensor_model):
    """Over the true traversable ground that the sensor sees (coverage_measure.visible_from): the
    share covered by a surface within 1° of the truth."""
    xy, t = true_ground(truth, pose[:2])
    seen = visible_from(truth, pose, xy, SENSOR_ELEVATION_DEG[sensor_model])
    return float(np.mean(covered_within(seg.map, truth, xy[seen], t[seen])))


@pytest.mark.parametrize("sensor_model, floor", [("hdl32", 0.80), ("os1-128", 0.90)])
@pytest.mark.parametrize("name", ["tab4-a", "tab4-c", "fig9-lateral", "valley", "step"])
def test_the_ground_a_single_scan_sees_is_in_the_map(name, sensor_model, floor):
    truth, pose, pts, label = scan_from_first_sensor(name, sensor_model)
    seg = slipnav.segment(pts, up="none", sensor=pose)
    assert seen_and_covered(seg, truth, pose, sensor_model) >= floor
    # Every large ground surface lies within 2° of the truth surface most of its points hit.
    for k, s in enumerate(seg.map.surfaces):
        hits = label[(seg.point_surface == k) & (label >= 0)]
        if s.traversable and len(hits) >= 50 and truth.surfaces[np.bincount(hits).argmax()].traversable:
            n = truth.surfaces[np.bincount(hits).argmax()].normal
            assert math.degrees(math.acos(min(1.0, abs(float(np.dot(s.normal, n)))))) <= 2.0, (k, s.normal, n)


def test_a_slope_falling_away_behind_a_crest_is_not_seen():
    # The ridge scene from its first sensor (1 m up, 3 m before the crest, which stands 0.43 m high):
    # a ray over the crest descends at under 11°, the far slope at 12°, so no beam reaches the far
    # slope's face: the LiDAR simulator returns nothing from it, and the measure of the ground seen
    # leaves it out while it keeps most of the near slope.
    truth, pose, pts, label = scan_from_first_sensor("ridge", "os1-128")
    xy, t = true_ground(truth, pose[:2])
    seen = visible_from(truth, pose, xy, SENSOR_ELEVATION_DEG["os1-128"])
    far = [i for i, s in enumerate(truth.surfaces) if s.normal[0] > 0.1]  # facing +x, away from the sensor
    near = [i for i, s in enumerate(truth.surfaces) if s.normal[0] < -0.1]
    assert len(far) == 1 and len(near) == 1
    assert not np.isin(label, far).any()
    assert not seen[np.isin(t, far)].any()
    assert seen[np.isin(t, near)].mean() > 0.5  # its foot lies below the lowest beam


def test_the_rays_start_at_the_sensor():
    # tab4-a's sensor stands 2 m from the scene's origin: with the rays taken from the origin
    # instead, the consecutive rings along them are not found and the tilted half stays in rings.
    truth, pose, pts, _ = scan_from_first_sensor("tab4-a", "hdl32")
    assert np.hypot(pose[0], pose[1]) > 1.5
    at_sensor = seen_and_covered(slipnav.segment(pts, up="none", sensor=pose), truth, pose, "hdl32")
    at_origin = seen_and_covered(slipnav.segment(pts, up="none"), truth, pose, "hdl32")
    assert at_sensor > 1.5 * at_origin, (at_sensor, at_origin)
    # The same scan in the sensor's own frame, where the default origin is the sensor, gives the same.
    local = slipnav.segment(pts - pose.astype(np.float32), up="none")
    assert len(local.map.surfaces) == len(slipnav.segment(pts, up="none", sensor=pose).map.surfaces)
    with pytest.raises(ValueError, match="sensor must be three finite numbers"):
        slipnav.segment(pts, up="none", sensor=(0.0, float("nan"), 1.0))


def test_a_drop_seen_from_above_is_not_bridged():
    # tab4-c: two parallel 10° planes with a 0.1 m step between them, the sensor on the upper one:
    # the riser faces away, and the rays crossing the edge leave a shadow on the lower plane. Were
    # the shadow bridged as a ring gap, the two planes would merge into one tilted between them.
    truth, pose, pts, _ = scan_from_first_sensor("tab4-c", "hdl32")
    upper, lower = truth.surfaces[0], truth.surfaces[1]
    assert abs(upper.offset_m - lower.offset_m) > 0.05
    seg = slipnav.segment(pts, up="none", sensor=pose)
    assert len(level_surfaces(seg, upper)) >= 1 and len(level_surfaces(seg, lower)) >= 1
    assert seen_and_covered(seg, truth, pose, "hdl32") >= 0.85


def test_segment_takes_the_sensor_from_the_command_line(cli, tmp_path):
    # The CLI's --sensor places the rays as segment(sensor=) does: the same map.
    truth, pose, pts, _ = scan_from_first_sensor("tab4-a", "hdl32")
    cloud = str(tmp_path / "scan.pcd")
    slipnav.write_pcd(cloud, pts)
    sensor = ",".join(f"{v:.17g}" for v in pose)
    done = run([cli, "segment", cloud, "--sensor", sensor, "-o", str(tmp_path / "m.json")])
    assert done.returncode == 0, done.stderr
    with open(tmp_path / "m.json") as f:
        surfaces = json.load(f)["surfaces"]
    assert len(surfaces) == len(slipnav.segment(slipnav.read_cloud(cloud), sensor=pose).map.surfaces)
    assert len(surfaces) != len(slipnav.segment(slipnav.read_cloud(cloud)).map.surfaces)
    bad = run([cli, "segment", cloud, "--sensor", "1,2", "-o", str(tmp_path / "b.json")])
    assert bad.returncode != 0 and "--sensor '1,2': expected x,y,z (metres)" in bad.stderr


def test_a_stream_started_at_the_voxel_a_scan_coarsened_to_gives_the_same_map():
    # A 32-beam scan of the two-ramp scene thinned to every 8th return: sparse enough to coarsen its
    # voxel. Segmented again from that voxel (as the next scans of a stream can be), the same map
    # and labels; a voxel no coarsening reaches is refused.
    truth = slipnav.scenes.generated("two-ramp")["truth"]
    sensor = np.array([-1.5, 0.0, 1.0 + (truth.height_at(-1.5, 0.0) or 0.0)])
    pts, _ = slipnav.scenes.sample_lidar("two-ramp", 3, "hdl32", [(sensor, 0.0)])
    pts = pts[::8]
    first = slipnav.segment(pts, up="none", sensor=sensor)
    assert first.voxel_m > 0.05
    again = slipnav.segment(pts, up="none", sensor=sensor, start_voxel_m=first.voxel_m)
    assert again.voxel_m == first.voxel_m
    assert again.map.to_json() == first.map.to_json()
    assert np.array_equal(again.point_surface, first.point_surface)
    with pytest.raises(ValueError, match="start_voxel_m"):
        slipnav.segment(pts, up="none", sensor=sensor, start_voxel_m=0.15)
